// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/report/report_folder.h"

#include <cerrno>
#include <cstring>

#include <QByteArray>
#include <QDir>
#include <QFileInfo>

#include <stdlib.h>
#include <unistd.h>

#include "common/errors.h"
#include "common/files.h"

namespace koopinv::app {
namespace {

QString systemReason(int error) { return QString::fromLocal8Bit(std::strerror(error)); }

}  // namespace

void checkReportParent(const QString& option, const QString& out) {
  const QString absolute = QFileInfo(out).absoluteFilePath();
  const QFileInfo given(absolute);
  if (given.exists() && !given.isDir())
    throw InputError(option, QStringLiteral("'%1' is a file, not a folder (expected a folder to write the report folder into)").arg(out));
  // The nearest folder that exists: the report folder and any missing parents are made in it.
  QString existing = absolute;
  while (!QFileInfo(existing).exists()) {
    const QString parent = QFileInfo(existing).path();
    if (parent == existing) break;
    existing = parent;
  }
  const QFileInfo base(existing);
  if (!base.isDir())
    throw InputError(option, QStringLiteral("'%1' cannot be created: '%2' is a file, not a folder").arg(out, existing));
  // Whether a folder can be made there, asked of the operating system itself (permissions, a
  // read-only file system, /proc), by making one and removing it.
  QByteArray probe = QDir(existing).filePath(QStringLiteral(".koopinv-check-XXXXXX")).toLocal8Bit();
  if (mkdtemp(probe.data()) == nullptr) {
    const int error = errno;
    throw InputError(option, QStringLiteral("cannot write a report under '%1': %2 (in '%3')").arg(out, systemReason(error), existing));
  }
  rmdir(probe.constData());
}

QString reportFolder(const QString& out, const QString& stem, bool force) {
  const QDir dir(out);
  const QString first = dir.filePath(stem);
  if (force || !QFileInfo::exists(first)) return first;
  for (int n = 2;; ++n) {
    const QString candidate = dir.filePath(QStringLiteral("%1~%2").arg(stem).arg(n));
    if (!QFileInfo::exists(candidate)) return candidate;
  }
}

QStringList publishReportFolder(const QString& folder, bool force, const std::function<QStringList(const QString&)>& draw) {
  // checkReportParent found that OUT can be made; the report's own folder is made by the writer.
  const QString out = QFileInfo(folder).absolutePath();
  if (!QDir().mkpath(out)) throw InputError(QStringLiteral("--out"), QStringLiteral("cannot create the folder '%1'").arg(out));
  FolderWriter writer(folder, QStringLiteral("--out"), force ? FolderWriter::Existing::replace : FolderWriter::Existing::refuse);
  QStringList files = draw(writer.staging());
  writer.commit();
  for (QString& file : files)
    if (file.startsWith(writer.staging())) file = folder + file.mid(writer.staging().size());
  return files;
}

}  // namespace koopinv::app
