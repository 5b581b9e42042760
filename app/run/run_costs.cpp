// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/run_costs.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <QJsonObject>
#include <QRegularExpression>

#include "common/errors.h"
#include "core/cost.h"

namespace koopinv::app {
namespace {

constexpr std::int64_t kStoredSeriesLimit = std::int64_t{2} << 30;  // 2 GiB per run

/// A limit read from a cgroup file: a number of bytes, or nothing for "max" or no file.
std::optional<std::int64_t> limitIn(const std::string& path) {
  std::ifstream file(path);
  std::string text;
  if (!(file >> text) || text == "max") return std::nullopt;
  try {
    const long long value = std::stoll(text);
    // cgroup v1 writes a huge number (close to 2^63) for "no limit".
    if (value <= 0 || value > (std::int64_t{1} << 60)) return std::nullopt;
    return value;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::int64_t cgroupLimit() {
  std::int64_t limit = std::numeric_limits<std::int64_t>::max();
  std::ifstream cgroups("/proc/self/cgroup");
  std::string line;
  while (std::getline(cgroups, line)) {
    // v2: "0::/path"; v1: "N:memory:/path" (or with other controllers joined by commas).
    const std::size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1);
    std::string path = line.substr(b + 1);
    const bool v2 = controllers.empty();
    if (!v2 && controllers.find("memory") == std::string::npos) continue;
    const std::string root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
    const std::string file = v2 ? "/memory.max" : "/memory.limit_in_bytes";
    // The process's cgroup and every parent up to the root: the tightest limit holds.
    for (;;) {
      if (const auto value = limitIn(root + path + file)) limit = std::min(limit, *value);
      if (path.empty() || path == "/") break;
      const std::size_t slash = path.find_last_of('/');
      path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }
  }
  return limit;
}

std::int64_t environmentLimit() {
  const QString text = qEnvironmentVariable("KOOPINV_MEMORY").trimmed();
  if (text.isEmpty()) return std::numeric_limits<std::int64_t>::max();
  const QRegularExpressionMatch match =
      QRegularExpression(QStringLiteral("^(\\d+(?:\\.\\d+)?)\\s*([KMGT]?)(?:i?B)?$"), QRegularExpression::CaseInsensitiveOption).match(text);
  if (!match.hasMatch())
    throw InputError(QStringLiteral("KOOPINV_MEMORY"),
                     QStringLiteral("expected a number of bytes, optionally with K, M, G or T (e.g. 8G), got '%1'").arg(text));
  static const QString units = QStringLiteral("KMGT");
  double bytes = match.captured(1).toDouble();
  const int power = match.captured(2).isEmpty() ? 0 : static_cast<int>(units.indexOf(match.captured(2).toUpper())) + 1;
  for (int i = 0; i < power; ++i) bytes *= 1024.0;
  if (!(bytes >= 1.0) || bytes > 9e18)
    throw InputError(QStringLiteral("KOOPINV_MEMORY"), QStringLiteral("expected a positive size below 8 EiB, got '%1'").arg(text));
  return static_cast<std::int64_t>(bytes);
}

QString countText(std::int64_t n) { return QString::number(n); }

QString suggestion(const QString& field) {
  return QStringLiteral("lower %1 or pass --allow-large").arg(field);
}

}  // namespace

std::vector<RunCost> estimateRunCosts(const std::vector<RunRequest>& requests, int threads, bool storing) {
  std::vector<RunCost> costs;
  for (const RunRequest& request : requests) {
    const LoadedStudy& loaded = *request.study;
    RunCost cost;
    cost.study = QString::fromStdString(loaded.study.name);
    cost.seed = request.seed;
    const std::vector<std::vector<std::size_t>> nests = caseNests(request);
    std::int64_t results = 0, largestWorking = 0, largestSingle = 0, largestTerm = -1;
    // The units of work are the nests (cases that differ only in M share one simulation).
    for (const std::vector<std::size_t>& nest : nests) {
      const CaseCost all = estimateNestCost(loaded.study.cases, nest, threads);
      const CaseCost one = threads > 1 ? estimateNestCost(loaded.study.cases, nest, 1) : all;
      cost.experiments += all.experiments;
      cost.steps += all.experimentSteps;
      results += all.resultBytes;
      largestWorking = std::max(largestWorking, all.workingBytes);
      largestSingle = std::max(largestSingle, one.workingBytes);
      const std::int64_t term = std::max(all.workingBytes, all.resultBytes);
      // The case named: the nest's member of the largest M (the one whose experiments it runs).
      std::size_t named = nest.front();
      for (const std::size_t c : nest)
        if (loaded.study.cases[c].identification.repetitions > loaded.study.cases[named].identification.repetitions) named = c;
      if (term > largestTerm) {
        largestTerm = term;
        cost.field = QString::fromStdString(all.field);
        cost.driver = QString::fromStdString(all.driver);
        cost.caseLabel = QString::fromStdString(loaded.study.cases[named].label);
      }
      // What is stored depends on each case's store_series.
      for (const std::size_t c : nest) {
        const CaseCost alone = nest.size() == 1 ? all : estimateCaseCost(loaded.study.cases[c], threads);
        const bool keeps = c < loaded.storeSeries.size() && loaded.storeSeries[c];
        cost.storedBytes += keeps ? alone.storedBytes : alone.storedBytes - alone.storedSeriesBytes;
        if (keeps && storing) cost.storedSeriesBytes += alone.storedSeriesBytes;
      }
    }
    const std::int64_t concurrent = std::min<std::int64_t>(threads, static_cast<std::int64_t>(nests.size()));
    if (!storing) cost.storedBytes = 0;
    cost.peakBytes = (storing ? 2 : 1) * results + largestWorking + std::max<std::int64_t>(0, concurrent - 1) * largestSingle;
    costs.push_back(cost);
  }
  return costs;
}

std::int64_t availableMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
  std::int64_t memory = pages > 0 && pageSize > 0 ? static_cast<std::int64_t>(pages) * pageSize
                                                  : std::numeric_limits<std::int64_t>::max();
  memory = std::min(memory, cgroupLimit());
  return std::min(memory, environmentLimit());
}

QString byteText(double bytes) {
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 6) {
    bytes /= 1024.0;
    ++unit;
  }
  return unit == 0 ? QStringLiteral("%1 B").arg(static_cast<std::int64_t>(bytes))
                   : QStringLiteral("%1 %2").arg(QString::number(bytes, 'g', bytes < 10 ? 2 : 3), QLatin1String(units[unit]));
}

QString costsText(const std::vector<RunCost>& costs, std::int64_t available) {
  QString text = QStringLiteral("cost (this machine has %1; a run may use half):\n").arg(byteText(static_cast<double>(available)));
  for (const RunCost& c : costs)
    text += QStringLiteral("  %1 seed %2: %3 experiments, %4 experiment-steps, peak about %5, stores about %6\n")
                .arg(c.study)
                .arg(c.seed)
                .arg(countText(c.experiments), countText(c.steps), byteText(static_cast<double>(c.peakBytes)),
                     byteText(static_cast<double>(c.storedBytes)));
  return text;
}

QJsonArray costsJson(const std::vector<RunCost>& costs) {
  QJsonArray array;
  for (const RunCost& c : costs)
    array.append(QJsonObject{{QStringLiteral("study"), c.study},
                             {QStringLiteral("seed"), static_cast<qint64>(c.seed)},
                             {QStringLiteral("experiments"), static_cast<qint64>(c.experiments)},
                             {QStringLiteral("steps"), static_cast<qint64>(c.steps)},
                             {QStringLiteral("peak_bytes"), static_cast<qint64>(c.peakBytes)},
                             {QStringLiteral("stored_bytes"), static_cast<qint64>(c.storedBytes)}});
  return array;
}

void refuseLargeRuns(const std::vector<RunCost>& costs, std::int64_t available) {
  for (const RunCost& c : costs) {
    const QString where = QStringLiteral("study %1, seed %2, case '%3'").arg(c.study).arg(c.seed).arg(c.caseLabel);
    if (c.peakBytes > available / 2)
      throw InputError(c.field, QStringLiteral("%1 need about %2 (%3; this machine has %4, and a run may use half); %5")
                                    .arg(c.driver, byteText(static_cast<double>(c.peakBytes)), where,
                                         byteText(static_cast<double>(available)), suggestion(c.field)));
    if (c.storedSeriesBytes > kStoredSeriesLimit)
      throw InputError(QStringLiteral("tracking.horizon"),
                       QStringLiteral("the stored series of the run would take about %1 (study %2, seed %3; at most 2 GiB per run); "
                                      "lower tracking.horizon, set \"store_series\": \"none\", or pass --allow-large")
                           .arg(byteText(static_cast<double>(c.storedSeriesBytes)), c.study)
                           .arg(c.seed));
  }
}

}  // namespace koopinv::app
