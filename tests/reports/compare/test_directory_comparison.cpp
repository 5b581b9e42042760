// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/directory_comparison: REF and NEW paired on real files in a temporary
// directory: by relative path and recursively, in natural order, sidecars beside their figures,
// hidden files and the output folder left out, what is missing, extra and ignored; then
// compared, with the entries ordered differing first, and the refusals of what cannot be
// compared.

#include <algorithm>

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "common/errors.h"
#include "reports/base/figure_export.h"
#include "reports/compare/directory_comparison.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::filled;
using testing::writeFileIn;

/// REF and NEW under one temporary folder.
struct Sides {
  QTemporaryDir dir;
  QString ref = dir.filePath(QStringLiteral("ref")), next = dir.filePath(QStringLiteral("new"));
  Sides() {
    QDir().mkpath(ref);
    QDir().mkpath(next);
  }
  void inRef(const QString& path, const QByteArray& bytes = "x") { writeFileIn(QDir(ref).filePath(path), bytes); }
  void inNew(const QString& path, const QByteArray& bytes = "x") { writeFileIn(QDir(next).filePath(path), bytes); }
  void inBoth(const QString& path, const QByteArray& bytes = "x") {
    inRef(path, bytes);
    inNew(path, bytes);
  }
};

QStringList pathsOf(const DirectoryPairing& pairing) {
  QStringList paths;
  for (const FigurePair& f : pairing.figures) paths << f.path;
  return paths;
}

const FigurePair& pairOf(const DirectoryPairing& pairing, const QString& path) {
  const auto found = std::find_if(pairing.figures.begin(), pairing.figures.end(), [&](const FigurePair& f) { return f.path == path; });
  EXPECT_NE(found, pairing.figures.end()) << path.toStdString();
  return *found;
}

TEST(PairDirectories, FiguresAreMatchedByRelativePathRecursivelyInNaturalOrder) {
  Sides s;
  s.inBoth(QStringLiteral("fig10-error.png"));
  s.inBoth(QStringLiteral("fig2-tracking.png"));
  s.inBoth(QStringLiteral("sub/deeper/fig1.pdf"));
  s.inRef(QStringLiteral("fig4-only-ref.png"));
  s.inNew(QStringLiteral("fig3-only-new.PDF"));
  const DirectoryPairing p = pairDirectories(s.ref, s.next, QString());
  EXPECT_EQ(pathsOf(p), (QStringList{QStringLiteral("fig2-tracking.png"), QStringLiteral("fig3-only-new.PDF"), QStringLiteral("fig4-only-ref.png"),
                                     QStringLiteral("fig10-error.png"), QStringLiteral("sub/deeper/fig1.pdf")}));
  const FigurePair& deep = pairOf(p, QStringLiteral("sub/deeper/fig1.pdf"));
  EXPECT_EQ(deep.reference, QDir(s.ref).filePath(QStringLiteral("sub/deeper/fig1.pdf")));
  EXPECT_EQ(deep.candidate, QDir(s.next).filePath(QStringLiteral("sub/deeper/fig1.pdf")));
  EXPECT_TRUE(deep.inReference && deep.inNew);
  const FigurePair& onlyRef = pairOf(p, QStringLiteral("fig4-only-ref.png"));
  EXPECT_TRUE(onlyRef.inReference);
  EXPECT_FALSE(onlyRef.inNew);
  const FigurePair& onlyNew = pairOf(p, QStringLiteral("fig3-only-new.PDF"));
  EXPECT_FALSE(onlyNew.inReference);
  EXPECT_TRUE(onlyNew.inNew);
  EXPECT_EQ(p.missing, QStringList{QStringLiteral("fig4-only-ref.png")});
  EXPECT_EQ(p.extra, QStringList{QStringLiteral("fig3-only-new.PDF")});
  EXPECT_TRUE(p.ignored.isEmpty());
}

TEST(PairDirectories, ASidecarIsAJsonBesideAFigureOfItsStemAndOtherFilesAreIgnored) {
  Sides s;
  s.inBoth(QStringLiteral("fig1.png"));
  s.inBoth(QStringLiteral("fig1.json"));
  s.inBoth(QStringLiteral("fig2.pdf"));
  s.inRef(QStringLiteral("fig2.json"));            // the sidecar went missing in NEW
  s.inNew(QStringLiteral("sub/fig3.png"));
  s.inNew(QStringLiteral("sub/fig3.json"));        // a new figure with its sidecar
  s.inRef(QStringLiteral("fig4.json"));            // the sidecar of a figure NEW has
  s.inNew(QStringLiteral("fig4.png"));
  s.inNew(QStringLiteral("stray.json"));           // no figure of that stem
  s.inBoth(QStringLiteral("notes.txt"));
  s.inRef(QStringLiteral("readme.md"));
  s.inNew(QStringLiteral("fig1.json.bak"));
  const DirectoryPairing p = pairDirectories(s.ref, s.next, QString());
  EXPECT_EQ(pathsOf(p), (QStringList{QStringLiteral("fig1.png"), QStringLiteral("fig2.pdf"), QStringLiteral("fig4.png"), QStringLiteral("sub/fig3.png")}));
  EXPECT_EQ(p.missing, (QStringList{QStringLiteral("fig2.json"), QStringLiteral("fig4.json")}));
  EXPECT_EQ(p.extra, (QStringList{QStringLiteral("fig4.png"), QStringLiteral("sub/fig3.json"), QStringLiteral("sub/fig3.png")}));
  EXPECT_EQ(p.ignored, (QStringList{QStringLiteral("fig1.json.bak (NEW only)"), QStringLiteral("notes.txt"), QStringLiteral("readme.md (REF only)"),
                                    QStringLiteral("stray.json (NEW only)")}));
}

TEST(PairDirectories, HiddenFilesAndTheOutputFolderAreLeftOut) {
  Sides s;
  s.inBoth(QStringLiteral("fig1.png"));
  s.inNew(QStringLiteral(".hidden.png"));
  s.inNew(QStringLiteral(".cache/fig9.png"));
  s.inNew(QStringLiteral("out/fig1.png-diff.png"));
  s.inNew(QStringLiteral("out/index.html"));
  s.inNew(QStringLiteral("output/fig5.png"));  // beside the output folder, not inside it
  const QString out = QDir::cleanPath(QDir(s.next).filePath(QStringLiteral("out")));
  const DirectoryPairing p = pairDirectories(s.ref, s.next, out);
  EXPECT_EQ(pathsOf(p), (QStringList{QStringLiteral("fig1.png"), QStringLiteral("output/fig5.png")}));
  EXPECT_EQ(p.extra, QStringList{QStringLiteral("output/fig5.png")});
  EXPECT_TRUE(p.ignored.isEmpty()) << p.ignored.join(QStringLiteral(", ")).toStdString();
  // Without a folder to skip, the output folder's files are NEW's like any other.
  EXPECT_EQ(pairDirectories(s.ref, s.next, QString()).ignored, QStringList{QStringLiteral("out/index.html (NEW only)")});
}

TEST(PairDirectories, AReferenceThatIsNoDirectoryHasNoFiles) {
  Sides s;
  s.inNew(QStringLiteral("fig1.png"));
  s.inNew(QStringLiteral("fig1.json"));
  const DirectoryPairing p = pairDirectories(s.dir.filePath(QStringLiteral("not-yet")), s.next, QString());
  EXPECT_EQ(pathsOf(p), QStringList{QStringLiteral("fig1.png")});
  EXPECT_FALSE(p.figures[0].inReference);
  EXPECT_TRUE(p.missing.isEmpty());
  EXPECT_EQ(p.extra, (QStringList{QStringLiteral("fig1.json"), QStringLiteral("fig1.png")}));
}

// --- compared -------------------------------------------------------------------------------

QByteArray png(QColor colour) { return encodePng(filled(20, 10, colour)); }

/// `base` with one pixel changed by `by` in red: an RMS of by / sqrt(600).
QByteArray pngWithOnePixel(int by) {
  QImage image = filled(20, 10, QColor(100, 100, 100));
  image.setPixelColor(3, 4, QColor(100 + by, 100, 100));
  return encodePng(image);
}

TEST(CompareInputs, EveryFigureIsComparedAndTheDifferingComeFirst) {
  Sides s;
  const QByteArray grey = pngWithOnePixel(0);
  s.inBoth(QStringLiteral("a-identical.png"), grey);
  s.inRef(QStringLiteral("b-within.png"), grey);
  s.inNew(QStringLiteral("b-within.png"), pngWithOnePixel(20));  // RMS 0.82
  s.inRef(QStringLiteral("c-differs.png"), grey);
  s.inNew(QStringLiteral("c-differs.png"), png(Qt::black));
  s.inRef(QStringLiteral("d-missing.png"), grey);
  s.inNew(QStringLiteral("e-extra.png"), grey);
  const ComparisonSummary summary = compareInputs(s.ref, s.next, {}, QString(), false);
  EXPECT_TRUE(summary.directories);
  EXPECT_EQ(summary.reference, s.ref);
  EXPECT_EQ(summary.candidate, s.next);
  ASSERT_EQ(summary.entries.size(), 5u);
  const std::vector<std::pair<QString, SummaryEntry::Status>> expected{
      {QStringLiteral("c-differs.png"), SummaryEntry::Status::differs},
      {QStringLiteral("d-missing.png"), SummaryEntry::Status::missingInNew},
      {QStringLiteral("e-extra.png"), SummaryEntry::Status::extraInNew},
      {QStringLiteral("b-within.png"), SummaryEntry::Status::withinTolerance},
      {QStringLiteral("a-identical.png"), SummaryEntry::Status::identical}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(summary.entries[i].path, expected[i].first) << i;
    EXPECT_EQ(summary.entries[i].status, expected[i].second) << i;
  }
  EXPECT_TRUE(summary.entries[0].comparison.has_value());
  EXPECT_FALSE(summary.entries[1].comparison.has_value());
  EXPECT_EQ(summary.entries[1].onlySidePath, QDir(s.ref).filePath(QStringLiteral("d-missing.png")));
  ASSERT_EQ(summary.entries[1].onlySide.size(), 1u);
  EXPECT_EQ(summary.entries[1].onlySide[0], grey);
  EXPECT_EQ(summary.entries[2].onlySidePath, QDir(s.next).filePath(QStringLiteral("e-extra.png")));
  EXPECT_EQ(summary.missingFiles, QStringList{QStringLiteral("d-missing.png")});
  EXPECT_EQ(summary.extraFiles, QStringList{QStringLiteral("e-extra.png")});
  EXPECT_TRUE(anyDifference(summary));
  EXPECT_EQ(statusName(summary.entries[1].status), QStringLiteral("missing in NEW"));
  // The tolerance decides between within and differs; without images nothing is kept.
  CompareOptions strict;
  strict.tolerance = 0.0;
  strict.keepImages = false;
  const ComparisonSummary zero = compareInputs(s.ref, s.next, strict, QString(), false);
  EXPECT_EQ(zero.entries[0].path, QStringLiteral("b-within.png"));  // both differ now: in their order
  EXPECT_EQ(zero.entries[0].status, SummaryEntry::Status::differs);
  EXPECT_EQ(zero.entries[1].path, QStringLiteral("c-differs.png"));
  EXPECT_EQ(zero.entries[2].path, QStringLiteral("d-missing.png"));
  EXPECT_TRUE(zero.entries[2].onlySide.empty());
}

TEST(CompareInputs, NothingDiffersWhenEveryFigureIsWithinTolerance) {
  Sides s;
  s.inRef(QStringLiteral("b.png"), pngWithOnePixel(0));
  s.inNew(QStringLiteral("b.png"), pngWithOnePixel(20));
  s.inBoth(QStringLiteral("notes.txt"));
  const ComparisonSummary summary = compareInputs(s.ref, s.next, {}, QString(), false);
  EXPECT_EQ(summary.entries.at(0).status, SummaryEntry::Status::withinTolerance);
  EXPECT_EQ(summary.ignoredFiles, QStringList{QStringLiteral("notes.txt")});
  EXPECT_FALSE(anyDifference(summary));
  // With no tolerance the figure differs, and so does the whole.
  CompareOptions strict;
  strict.tolerance = 0.0;
  EXPECT_TRUE(anyDifference(compareInputs(s.ref, s.next, strict, QString(), false)));
  // A sidecar on one side only is a difference, of its own and of its figure.
  s.inNew(QStringLiteral("b.json"), QJsonDocument(testing::sidecar({{"y", {1.0}}})).toJson());
  const ComparisonSummary lopsided = compareInputs(s.ref, s.next, {}, QString(), false);
  EXPECT_EQ(lopsided.extraFiles, QStringList{QStringLiteral("b.json")});
  EXPECT_EQ(lopsided.entries.at(0).status, SummaryEntry::Status::differs);
  EXPECT_TRUE(anyDifference(lopsided));
}

TEST(CompareInputs, TwoFilesAreOneEntryNamedByTheNewFile) {
  Sides s;
  s.inRef(QStringLiteral("x/ref.png"), png(Qt::white));
  s.inNew(QStringLiteral("y/new.png"), png(Qt::white));
  const QString ref = QDir(s.ref).filePath(QStringLiteral("x/ref.png")), next = QDir(s.next).filePath(QStringLiteral("y/new.png"));
  const ComparisonSummary summary = compareInputs(ref, next, {}, QString(), false);
  EXPECT_FALSE(summary.directories);
  ASSERT_EQ(summary.entries.size(), 1u);
  EXPECT_EQ(summary.entries[0].path, QStringLiteral("new.png"));
  EXPECT_EQ(summary.entries[0].status, SummaryEntry::Status::identical);
  EXPECT_FALSE(anyDifference(summary));
  // A reference that does not exist yet (--update): NEW's kind, and the figure extra.
  const QString fresh = s.dir.filePath(QStringLiteral("fresh/fig.png"));
  const ComparisonSummary added = compareInputs(fresh, next, {}, QString(), true);
  ASSERT_EQ(added.entries.size(), 1u);
  EXPECT_EQ(added.entries[0].status, SummaryEntry::Status::extraInNew);
  EXPECT_EQ(added.extraFiles, QStringList{QStringLiteral("new.png")});
  EXPECT_EQ(testing::messageOf<InputError>([&] { compareInputs(fresh, next, {}, QString(), false); }),
            fresh + QStringLiteral(": no such file or directory"));
}

TEST(CompareInputs, WhatCannotBeComparedIsRefusedWithItsName) {
  Sides s;
  s.inBoth(QStringLiteral("fig1.png"), png(Qt::white));
  const QString file = QDir(s.ref).filePath(QStringLiteral("fig1.png"));
  const auto message = [&](const QString& ref, const QString& next) {
    return testing::messageOf<InputError>([&] { compareInputs(ref, next, {}, QString(), false); });
  };
  // NEW is looked at first.
  const QString none = s.dir.filePath(QStringLiteral("none")), other = s.dir.filePath(QStringLiteral("other"));
  EXPECT_EQ(message(other, none), none + QStringLiteral(": no such file or directory"));
  EXPECT_EQ(message(file, s.next), QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file (%1) "
                                                  "and a directory (%2)")
                                       .arg(file, s.next));
  s.inNew(QStringLiteral("fig1.pdf"), "%PDF-1.4\n%%EOF\n");
  EXPECT_EQ(message(file, QDir(s.next).filePath(QStringLiteral("fig1.pdf"))),
            QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file (%1) and a PDF file (%2)")
                .arg(file, QDir(s.next).filePath(QStringLiteral("fig1.pdf"))));
  s.inNew(QStringLiteral("notes.png"), "not a figure\n");
  EXPECT_EQ(message(file, QDir(s.next).filePath(QStringLiteral("notes.png"))),
            QDir(s.next).filePath(QStringLiteral("notes.png")) + QStringLiteral(": not a PNG image (it does not start with the PNG signature)"));
  // A figure inside a directory that is cut short, or that is on one side only and no figure.
  Sides d;
  d.inBoth(QStringLiteral("fig1.png"), png(Qt::white));
  d.inRef(QStringLiteral("sub/fig2.png"), png(Qt::white));
  d.inNew(QStringLiteral("sub/fig2.png"), png(Qt::white).left(40));
  EXPECT_TRUE(message(d.ref, d.next).startsWith(QDir(d.next).filePath(QStringLiteral("sub/fig2.png")) + QStringLiteral(": truncated PNG")))
      << message(d.ref, d.next).toStdString();
  d.inNew(QStringLiteral("sub/fig2.png"), png(Qt::white));
  d.inRef(QStringLiteral("gone.png"), "GIF89a");
  EXPECT_EQ(message(d.ref, d.next),
            QDir(d.ref).filePath(QStringLiteral("gone.png")) + QStringLiteral(": not a PNG image (it does not start with the PNG signature)"));
}

}  // namespace
}  // namespace koopinv::reports
