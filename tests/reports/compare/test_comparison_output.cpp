// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/comparison_folder and comparison_text: the output folder on real files (a
// diff image per differing page, named by the figure's path and page, the summary page last)
// and the text and JSON that koopinv compare prints of it.

#include <stdexcept>

#include <gtest/gtest.h>

#include <QDir>
#include <QDirIterator>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "common/errors.h"
#include "reports/compare/comparison_folder.h"
#include "reports/compare/comparison_text.h"
#include "reports/compare/summary_page.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::filled;
using testing::writeFileIn;

/// REF and NEW: sub/x.png differs, y.pdf differs on its second page only, z.png is the same,
/// and NEW lacks z.png's sidecar.
struct Compared {
  QTemporaryDir dir;
  QString ref = dir.filePath(QStringLiteral("ref")), next = dir.filePath(QStringLiteral("new")), out = dir.filePath(QStringLiteral("out"));
  ComparisonSummary summary;
  Compared() {
    writeFileIn(QDir(ref).filePath(QStringLiteral("sub/x.png")), pngBytes(filled(20, 10, Qt::white)));
    writeFileIn(QDir(next).filePath(QStringLiteral("sub/x.png")), pngBytes(filled(20, 10, Qt::black)));
    testing::writePdf(QDir(ref).filePath(QStringLiteral("y.pdf")), {Qt::white, Qt::white});
    testing::writePdf(QDir(next).filePath(QStringLiteral("y.pdf")), {Qt::white, Qt::blue});
    for (const QString& side : {ref, next}) writeFileIn(QDir(side).filePath(QStringLiteral("z.png")), pngBytes(filled(20, 10, Qt::red)));
    writeFileIn(QDir(ref).filePath(QStringLiteral("z.json")), QJsonDocument(testing::sidecar({{"y", {1.0}}})).toJson());
    summary = compareInputs(ref, next, {}, QString(), false);
  }
  const FigureComparison& comparison(const QString& path) const {
    for (const SummaryEntry& e : summary.entries)
      if (e.path == path) return *e.comparison;
    throw std::logic_error("no such entry");
  }
};

TEST(ComparisonFolder, ADiffImagePerDifferingPageAndTheSummaryPage) {
  const Compared c;
  const QString index = writeComparisonFolder(c.summary, c.out);
  EXPECT_EQ(index, QDir(c.out).filePath(QStringLiteral("index.html")));
  EXPECT_EQ(testing::fileBytes(index), summaryHtml(c.summary));
  EXPECT_EQ(testing::fileBytes(QDir(c.out).filePath(QStringLiteral("sub/x.png-diff.png"))), c.comparison(QStringLiteral("sub/x.png")).pages[0].diffPng);
  // Page 2 of y.pdf differs, page 1 does not: one diff image, named by its page.
  EXPECT_EQ(testing::fileBytes(QDir(c.out).filePath(QStringLiteral("y.pdf-p2-diff.png"))), c.comparison(QStringLiteral("y.pdf")).pages[1].diffPng);
  QStringList written;
  QDirIterator it(c.out, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) written << QDir(c.out).relativeFilePath(it.next());
  written.sort();
  EXPECT_EQ(written, (QStringList{QStringLiteral("index.html"), QStringLiteral("sub/x.png-diff.png"), QStringLiteral("y.pdf-p2-diff.png")}));
  EXPECT_EQ(diffImagePath(QStringLiteral("o"), QStringLiteral("a/b.png"), c.comparison(QStringLiteral("sub/x.png")), 1), QStringLiteral("o/a/b.png-diff.png"));
}

TEST(ComparisonFolder, AnOutputThatIsAFileIsRefused) {
  const Compared c;
  writeFileIn(c.out, "a file");
  EXPECT_EQ(testing::messageOf<InputError>([&] { writeComparisonFolder(c.summary, c.out); }),
            QStringLiteral("--out: cannot create the folder %1").arg(c.out));
}

TEST(ComparisonText, AVerdictPerFigureTheCountsAndThePage) {
  const Compared c;
  const QString text = comparisonText(c.summary, QStringLiteral("out"), QStringLiteral("out/index.html"));
  const QStringList lines = text.split(QLatin1Char('\n'));
  EXPECT_EQ(lines.first(), QStringLiteral("comparing %1 (new) with %2 (reference): RMS tolerance 3, data tolerance 0").arg(c.next, c.ref));
  EXPECT_TRUE(lines.contains(QStringLiteral("differs           sub/x.png"))) << text.toStdString();
  EXPECT_TRUE(lines.contains(QStringLiteral("    diff image: out/sub/x.png-diff.png"))) << text.toStdString();
  EXPECT_TRUE(lines.contains(QStringLiteral("    diff image: out/y.pdf-p2-diff.png"))) << text.toStdString();
  EXPECT_TRUE(lines.contains(QStringLiteral("    why it differs: no sidecar beside the new figure (the reference has %1)")
                                 .arg(QDir(c.ref).filePath(QStringLiteral("z.json")))))
      << text.toStdString();
  EXPECT_TRUE(lines.contains(QStringLiteral("sidecars missing in NEW: z.json"))) << text.toStdString();
  EXPECT_TRUE(text.endsWith(QStringLiteral("3 of 3 figure(s) differ, 1 file(s) missing in NEW, 0 within tolerance, 0 identical\n"
                                           "summary page: out/index.html\n")))
      << text.toStdString();
  EXPECT_EQ(countsLine(c.summary), QStringLiteral("3 of 3 figure(s) differ, 1 file(s) missing in NEW, 0 within tolerance, 0 identical\n"));
}

TEST(ComparisonText, TheJsonNamesTheDiffImagesWritten) {
  const Compared c;
  const QJsonObject json = comparisonJson(c.summary, QStringLiteral("out"), QStringLiteral("out/index.html"));
  EXPECT_EQ(json[QStringLiteral("summary")].toString(), QStringLiteral("out/index.html"));
  EXPECT_TRUE(json[QStringLiteral("differs")].toBool());
  EXPECT_EQ(json[QStringLiteral("missing")].toArray(), QJsonArray{QStringLiteral("z.json")});
  for (const QJsonValue& f : json[QStringLiteral("figures")].toArray()) {
    if (f[QStringLiteral("path")].toString() != QStringLiteral("y.pdf")) continue;
    EXPECT_EQ(f[QStringLiteral("kind")].toString(), QStringLiteral("pdf"));
    const QJsonArray pages = f[QStringLiteral("pages")].toArray();
    ASSERT_EQ(pages.size(), 2);
    EXPECT_TRUE(pages[0][QStringLiteral("diff_image")].isNull());
    EXPECT_EQ(pages[1][QStringLiteral("diff_image")].toString(), QStringLiteral("out/y.pdf-p2-diff.png"));
    EXPECT_EQ(pages[0][QStringLiteral("rms")].toDouble(-1), 0.0);
    EXPECT_GT(pages[1][QStringLiteral("rms")].toDouble(), 3.0);
  }
  // Without a folder (--update), no diff image is named.
  EXPECT_TRUE(entryJson(c.summary.entries[0], QString())[QStringLiteral("pages")][0][QStringLiteral("diff_image")].isNull());
  EXPECT_FALSE(entryJson(c.summary.entries[0], QStringLiteral("out"))[QStringLiteral("pages")][0][QStringLiteral("diff_image")].isNull());
}

}  // namespace
}  // namespace koopinv::reports
