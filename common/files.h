// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file files.h
/// Whole files, read and written in one place. A file is written whole or not at all (QSaveFile
/// writes a temporary beside it and renames it over the target), and a folder likewise
/// (FolderWriter: a hidden sibling renamed into place). Every failure names the file and says
/// why (Qt's error string).
///
/// Two kinds of failure: FileError for files koopinv makes itself (a report's figures: a
/// failure there is the machine's, reported as an internal failure), and InputError for a path
/// the user named (readWholeFile, writeWholeFile, FolderWriter: exit code 2).

#include <stdexcept>

#include <QByteArray>
#include <QString>

namespace koopinv {

/// A file that could not be read or written. what() is "cannot read <path>: <reason>" or
/// "cannot write <path>: <reason>".
class FileError : public std::runtime_error {
 public:
  FileError(const QString& what, const QString& path, const QString& reason);
  const QString& path() const { return path_; }
  const QString& reason() const { return reason_; }  ///< Qt's error string

 private:
  QString path_, reason_;
};

/// The bytes of the file at `path`. Throws FileError when it cannot be opened or read.
QByteArray readFileBytes(const QString& path);

/// Writes `bytes` to `path` whole or not at all. Throws FileError.
void writeFileAtomically(const QString& path, const QByteArray& bytes);

/// The bytes of a file the user named; one that cannot be read is an InputError on the path
/// ("cannot read the file: <reason>").
QByteArray readWholeFile(const QString& path);

/// The bytes of a figure or sidecar the user named (koopinv compare): an InputError on the path
/// says "no such file or directory", "is a directory, expected a file" or "cannot be read
/// (<reason>)".
QByteArray readNamedFile(const QString& path);

/// Writes `bytes` to a path the user named, whole or not at all; a failure is an InputError on
/// `field` (the option that named the path, or empty): "cannot write '<path>': <reason>".
void writeWholeFile(const QString& path, const QByteArray& bytes, const QString& field);

/// The SHA-256 of `bytes` in lower-case hex.
QString sha256Hex(const QByteArray& bytes);

/// A folder written whole or not at all: the files go into a hidden sibling that is renamed to
/// `path` at commit(); a writer destroyed before commit() removes it. With Existing::refuse,
/// `path` must not exist, or be an empty folder (rename(2) replaces an empty folder in one step,
/// so it is never lost); with Existing::replace, a folder at `path` is replaced whole at commit():
/// moved aside, the new one renamed into place, the old one removed (and put back if the rename
/// fails). Refusals are InputErrors on `option`, the option that named the folder.
class FolderWriter {
 public:
  enum class Existing { refuse, replace };
  FolderWriter(const QString& path, const QString& option, Existing existing = Existing::refuse);
  ~FolderWriter();
  FolderWriter(const FolderWriter&) = delete;
  FolderWriter& operator=(const FolderWriter&) = delete;

  /// Writes the file `name` of the folder.
  void write(const QString& name, const QByteArray& bytes);
  /// The hidden folder the files go into, for a writer of its own (a report's renderer).
  const QString& staging() const { return staging_; }
  /// Moves the finished folder into place.
  void commit();

 private:
  QString path_, staging_;
  Existing existing_;
  bool committed_ = false;
};

}  // namespace koopinv
