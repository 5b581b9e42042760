// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Whole files' bytes, as the tests look at them: to check that a refused input was left byte for
/// byte as it was.

#include <optional>

#include <gtest/gtest.h>
#include <QByteArray>
#include <QFile>
#include <QFileInfo>
#include <QString>

namespace koopinv::testing {

/// The bytes of the regular file at `path`, or nothing when there is none.
inline std::optional<QByteArray> fileBytes(const QString& path) {
  QFile file(path);
  if (!QFileInfo(path).isFile() || !file.open(QIODevice::ReadOnly)) return std::nullopt;
  return file.readAll();
}

inline void writeFile(const QString& path, const QByteArray& bytes) {
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(file.write(bytes), bytes.size());
}

}  // namespace koopinv::testing
