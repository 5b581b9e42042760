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

FolderWriter::FolderWriter(const QString& path, const QString& option) : path_(QDir::cleanPath(path)) {
  const QFileInfo info(path_);
  if (info.exists() && !(info.isDir() && QDir(path_).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden)))
    throw InputError(option, QStringLiteral("expected a new or empty folder, got '%1', which exists: nothing is overwritten").arg(path));
  const QFileInfo parent(info.absolutePath());
  if (!parent.isDir()) throw InputError(option, QStringLiteral("the folder '%1' does not exist").arg(info.absolutePath()));
  staging_ = QDir(info.absolutePath()).filePath(QStringLiteral(".%1.partial-%2").arg(info.fileName()).arg(::getpid()));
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
  // rename(2) replaces an empty folder in one step, so the user's empty folder is never lost.
  if (std::rename(QFile::encodeName(staging_).constData(), QFile::encodeName(path_).constData()) != 0)
    throw InputError(path_, QStringLiteral("cannot move the finished folder into place (%1)").arg(QString::fromLocal8Bit(std::strerror(errno))));
  committed_ = true;
}

}  // namespace koopinv
