// SPDX-License-Identifier: GPL-3.0-or-later
// common/files: the one reader and the one atomic writer of whole files, the folder written
// whole or not at all, and the messages that name the path, on real files in a temporary folder.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>

#include "common/errors.h"
#include "common/files.h"

namespace koopinv {
namespace {

void writeFile(const QString& path, const QByteArray& bytes) {
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(file.write(bytes), bytes.size());
}

template <class Error, class F>
QString messageOf(F&& f) {
  try {
    f();
  } catch (const Error& error) {
    return QString::fromUtf8(error.what());
  }
  return QStringLiteral("(nothing thrown)");
}

TEST(Files, TheReaderReturnsEveryByteAndNamesWhatItCannotRead) {
  const QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("a.bin"));
  const QByteArray bytes("\0\1\2\xff", 4);
  writeFile(file, bytes);
  EXPECT_EQ(readFileBytes(file), bytes);
  EXPECT_EQ(readWholeFile(file), bytes);
  EXPECT_EQ(readNamedFile(file), bytes);

  const QString none = dir.filePath(QStringLiteral("none.csv"));
  const QString noSuchFile = messageOf<FileError>([&] { readFileBytes(none); });
  EXPECT_TRUE(noSuchFile.startsWith(QStringLiteral("cannot read ") + none + QStringLiteral(": "))) << noSuchFile.toStdString();
  // A path the user named is input (exit code 2), with the reason Qt gives.
  EXPECT_TRUE(messageOf<InputError>([&] { readWholeFile(none); }).startsWith(none + QStringLiteral(": cannot read the file: ")));
  EXPECT_EQ(messageOf<InputError>([&] { readWholeFile(dir.path()); }),
            dir.path() + QStringLiteral(": cannot read the file: file to open is a directory"));
  EXPECT_EQ(messageOf<InputError>([&] { readNamedFile(none); }), none + QStringLiteral(": no such file or directory"));
  EXPECT_EQ(messageOf<InputError>([&] { readNamedFile(dir.path()); }), dir.path() + QStringLiteral(": is a directory, expected a file"));
}

TEST(Files, TheWriterReplacesAFileWholeAndLeavesItAsItWasWhenItFails) {
  const QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("out.txt"));
  writeFileAtomically(file, "first");
  writeWholeFile(file, "second", QStringLiteral("-o"));
  EXPECT_EQ(readFileBytes(file), QByteArray("second"));
  // Into a folder that does not exist: refused, naming the option and the path; nothing made.
  const QString missing = dir.filePath(QStringLiteral("no/such/folder/out.txt"));
  const QString message = messageOf<InputError>([&] { writeWholeFile(missing, "x", QStringLiteral("-o")); });
  EXPECT_TRUE(message.startsWith(QStringLiteral("-o: cannot write '") + missing + QStringLiteral("': "))) << message.toStdString();
  EXPECT_TRUE(messageOf<FileError>([&] { writeFileAtomically(missing, "x"); }).startsWith(QStringLiteral("cannot write ") + missing));
  EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("no"))));
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden), QStringList{QStringLiteral("out.txt")});
}

TEST(Files, AFolderAppearsWholeAtCommitAndNotAtAllWithout) {
  const QTemporaryDir dir;
  const QString out = dir.filePath(QStringLiteral("plan"));
  {
    FolderWriter folder(out, QStringLiteral("--out"));
    folder.write(QStringLiteral("a.csv"), "t,u\n0,1\n");
    EXPECT_FALSE(QFileInfo::exists(out)) << "visible before commit";
  }  // destroyed without commit
  EXPECT_FALSE(QFileInfo::exists(out));
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden), QStringList{}) << "a staging folder was left";

  FolderWriter folder(out, QStringLiteral("--out"));
  folder.write(QStringLiteral("a.csv"), "t,u\n0,1\n");
  folder.write(QStringLiteral("b.csv"), "t,u\n0,2\n");
  folder.commit();
  EXPECT_EQ(QDir(out).entryList(QDir::Files, QDir::Name), (QStringList{QStringLiteral("a.csv"), QStringLiteral("b.csv")}));
  EXPECT_EQ(readFileBytes(QDir(out).filePath(QStringLiteral("b.csv"))), QByteArray("t,u\n0,2\n"));

  // A folder that holds something is never overwritten; an empty one is replaced.
  EXPECT_EQ(messageOf<InputError>([&] { FolderWriter again(out, QStringLiteral("--out")); }),
            QStringLiteral("--out: expected a new or empty folder, got '%1', which exists: nothing is overwritten").arg(out));
  const QString empty = dir.filePath(QStringLiteral("empty"));
  ASSERT_TRUE(QDir().mkpath(empty));
  FolderWriter intoEmpty(empty, QStringLiteral("--out"));
  intoEmpty.write(QStringLiteral("c.csv"), "c");
  intoEmpty.commit();
  EXPECT_EQ(QDir(empty).entryList(QDir::Files), QStringList{QStringLiteral("c.csv")});
  EXPECT_EQ(messageOf<InputError>([&] { FolderWriter orphan(dir.filePath(QStringLiteral("x/y")), QStringLiteral("--out")); }),
            QStringLiteral("--out: the folder '%1' does not exist").arg(dir.filePath(QStringLiteral("x"))));
}

TEST(Files, AReplacingFolderWriterReplacesTheFolderWholeAtCommitAndLeavesItWithout) {
  const QTemporaryDir dir;
  const QString out = dir.filePath(QStringLiteral("report"));
  ASSERT_TRUE(QDir().mkpath(out));
  writeFileAtomically(QDir(out).filePath(QStringLiteral("old.txt")), "old");
  {
    FolderWriter folder(out, QStringLiteral("--out"), FolderWriter::Existing::replace);
    writeFileAtomically(QDir(folder.staging()).filePath(QStringLiteral("new.txt")), "new");  // a writer of its own
  }  // destroyed without commit: the old folder as it was
  EXPECT_EQ(QDir(out).entryList(QDir::Files), QStringList{QStringLiteral("old.txt")});
  FolderWriter folder(out, QStringLiteral("--out"), FolderWriter::Existing::replace);
  folder.write(QStringLiteral("new.txt"), "new");
  folder.commit();
  EXPECT_EQ(QDir(out).entryList(QDir::Files), QStringList{QStringLiteral("new.txt")});
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden), QStringList{QStringLiteral("report")})
      << "a hidden folder was left";
}

TEST(Files, Sha256IsTheStandardDigestInLowerCaseHex) {
  // FIPS 180-2, appendix B.1: SHA-256("abc").
  EXPECT_EQ(sha256Hex("abc"), QStringLiteral("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
  EXPECT_EQ(sha256Hex(QByteArray()), QStringLiteral("e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
}

}  // namespace
}  // namespace koopinv
