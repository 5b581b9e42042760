// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/report/report_folder.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include <QByteArray>
#include <QDir>
#include <QFileInfo>

#include <stdlib.h>
#include <unistd.h>

#include "common/errors.h"

namespace koopinv::app {
namespace {

QString systemReason(int error) { return QString::fromLocal8Bit(std::strerror(error)); }

/// A sibling of `folder`: its parent, "." + its name + `tag` + the process id.
QString hiddenSibling(const QString& folder, const char* tag) {
  const QFileInfo info(folder);
  return info.dir().filePath(QStringLiteral(".%1.%2-%3").arg(info.fileName(), QString::fromLatin1(tag)).arg(getpid()));
}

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
  const QString staging = hiddenSibling(folder, "partial");
  QDir(staging).removeRecursively();  // left by a process of the same id that was killed
  QStringList files;
  try {
    if (!QDir().mkpath(staging))
      throw InputError(QFileInfo(folder).path(), QStringLiteral("cannot create the folder '%1'").arg(staging));
    files = draw(staging);
  } catch (...) {
    QDir(staging).removeRecursively();
    throw;
  }
  const QByteArray from = staging.toLocal8Bit(), to = folder.toLocal8Bit();
  QString replaced;
  if (force && QFileInfo::exists(folder)) {
    replaced = hiddenSibling(folder, "replaced");
    QDir(replaced).removeRecursively();
    if (std::rename(to.constData(), replaced.toLocal8Bit().constData()) != 0) {
      const int error = errno;
      QDir(staging).removeRecursively();
      throw InputError(folder, QStringLiteral("cannot move the old report folder aside to replace it: %1").arg(systemReason(error)));
    }
  }
  if (std::rename(from.constData(), to.constData()) != 0) {
    const int error = errno;
    if (!replaced.isEmpty()) std::rename(replaced.toLocal8Bit().constData(), to.constData());  // the old one back
    QDir(staging).removeRecursively();
    throw InputError(folder, QStringLiteral("cannot move the finished report into place: %1").arg(systemReason(error)));
  }
  if (!replaced.isEmpty()) QDir(replaced).removeRecursively();
  for (QString& file : files)
    if (file.startsWith(staging)) file = folder + file.mid(staging.size());
  return files;
}

}  // namespace koopinv::app
