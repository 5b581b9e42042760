// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The runs a koopinv command reports on stdout with --json ({"runs": [{"run_id": ...}, ...]}).

#include <cstdint>
#include <vector>

#include <QJsonArray>
#include <QJsonObject>
#include <QJsonValue>

namespace koopinv::testing {

/// The run ids of `runJson`, in its order; -1 for a run without one.
inline std::vector<std::int64_t> runIds(const QJsonObject& runJson) {
  std::vector<std::int64_t> ids;
  for (const QJsonValue& run : runJson[QStringLiteral("runs")].toArray()) ids.push_back(run[QStringLiteral("run_id")].toInteger(-1));
  return ids;
}

}  // namespace koopinv::testing
