// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <unistd.h>

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>

#include "common/errors.h"

namespace koopinv {

FileError::FileError(const QString& what, const QString& path, const QString& reason)
    : std::runtime_error(what.toStdString()), path_(path), reason_(reason) {}

QByteArray readFileBytes(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly))
    throw FileError(QStringLiteral("cannot read %1: %2").arg(path, file.errorString()), path, file.errorString());
  const QByteArray bytes = file.readAll();
  if (file.error() != QFileDevice::NoError)
    throw FileError(QStringLiteral("cannot read %1: %2").arg(path, file.errorString()), path, file.errorString());
  return bytes;
}

void writeFileAtomically(const QString& path, const QByteArray& bytes) {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size() || !file.commit())
    throw FileError(QStringLiteral("cannot write %1: %2").arg(path, file.errorString()), path, file.errorString());
}

QByteArray readWholeFile(const QString& path) {
  try {
    return readFileBytes(path);
  } catch (const FileError& error) {
    throw InputError(path, "cannot read the file: " + error.reason());
  }
}

QByteArray readNamedFile(const QString& path) {
  const QFileInfo info(path);
  if (!info.exists()) throw InputError(path, QStringLiteral("no such file or directory"));
  if (info.isDir()) throw InputError(path, QStringLiteral("is a directory, expected a file"));
  try {
    return readFileBytes(path);
  } catch (const FileError& error) {
    throw InputError(path, QStringLiteral("cannot be read (%1)").arg(error.reason()));
  }
}

void writeWholeFile(const QString& path, const QByteArray& bytes, const QString& field) {
  try {
    writeFileAtomically(path, bytes);
  } catch (const FileError& error) {
    throw InputError(field, QStringLiteral("cannot write '%1': %2").arg(path, error.reason()));
  }
}

QString sha256Hex(const QByteArray& bytes) {
  return QString::fromLatin1(QCryptographicHash::hash(bytes, QCryptographicHash::Sha256).toHex());
}

namespace {

QString systemReason() { return QString::fromLocal8Bit(std::strerror(errno)); }

/// The hidden sibling of `path` (an absolute, clean path): ".<name>.<tag>-<pid>" beside it.
QString hiddenSibling(const QString& path, const char* tag) {
  const QFileInfo info(path);
  return QDir(info.absolutePath()).filePath(QStringLiteral(".%1.%2-%3").arg(info.fileName(), QString::fromLatin1(tag)).arg(::getpid()));
}

}  // namespace

FolderWriter::FolderWriter(const QString& path, const QString& option, Existing existing)
    : path_(QDir::cleanPath(path)), existing_(existing) {
  const QFileInfo info(path_);
  if (existing_ == Existing::refuse && info.exists() &&
      !(info.isDir() && QDir(path_).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden)))
    throw InputError(option, QStringLiteral("expected a new or empty folder, got '%1', which exists: nothing is overwritten").arg(path));
  const QFileInfo parent(info.absolutePath());
  if (!parent.isDir())
    throw InputError(option, QStringLiteral("the folder '%1' does not exist").arg(info.absolutePath()));
  staging_ = hiddenSibling(path_, "partial");
  QDir(staging_).removeRecursively();
  if (!QDir().mkpath(staging_)) throw InputError(option, QStringLiteral("cannot create a folder in '%1'").arg(info.absolutePath()));
}

FolderWriter::~FolderWriter() {
  if (!committed_) QDir(staging_).removeRecursively();
}

void FolderWriter::write(const QString& name, const QByteArray& bytes) {
  writeWholeFile(QDir(staging_).filePath(name), bytes, QString());
}

void FolderWriter::commit() {
  const QByteArray from = QFile::encodeName(staging_), to = QFile::encodeName(path_);
  QByteArray aside;
  if (existing_ == Existing::replace && QFileInfo::exists(path_)) {
    aside = QFile::encodeName(hiddenSibling(path_, "replaced"));
    QDir(QFile::decodeName(aside)).removeRecursively();
    if (std::rename(to.constData(), aside.constData()) != 0)
      throw InputError(path_, QStringLiteral("cannot move the old folder aside to replace it (%1)").arg(systemReason()));
  }
  // rename(2) replaces an empty folder in one step, so the user's empty folder is never lost.
  if (std::rename(from.constData(), to.constData()) != 0) {
    const QString reason = systemReason();
    if (!aside.isEmpty()) std::rename(aside.constData(), to.constData());  // the old one back
    throw InputError(path_, QStringLiteral("cannot move the finished folder into place (%1)").arg(reason));
  }
  committed_ = true;
  if (!aside.isEmpty()) QDir(QFile::decodeName(aside)).removeRecursively();
}

}  // namespace koopinv
