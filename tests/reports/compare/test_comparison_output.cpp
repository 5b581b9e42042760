// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/comparison_folder and comparison_text: the output folder on real files (a
// diff image per differing page, named by the figure's path and page, the summary page last)
// and the text and JSON that koopinv compare prints of it.

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <QDir>
#include <QDirIterator>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "common/errors.h"
#include "reports/base/figure_export.h"
#include "reports/compare/comparison_folder.h"
#include "reports/compare/comparison_text.h"
#include "reports/compare/figure_file.h"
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
    writeFileIn(QDir(ref).filePath(QStringLiteral("sub/x.png")), encodePng(filled(20, 10, Qt::white)));
    writeFileIn(QDir(next).filePath(QStringLiteral("sub/x.png")), encodePng(filled(20, 10, Qt::black)));
    testing::writePdf(QDir(ref).filePath(QStringLiteral("y.pdf")), {Qt::white, Qt::white});
    testing::writePdf(QDir(next).filePath(QStringLiteral("y.pdf")), {Qt::white, Qt::blue});
    for (const QString& side : {ref, next}) writeFileIn(QDir(side).filePath(QStringLiteral("z.png")), encodePng(filled(20, 10, Qt::red)));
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

/// `pdf` with its creation date set to another time, digit for digit: a report drawn again later.
QByteArray drawnLater(QByteArray pdf) {
  const qsizetype at = pdf.indexOf("/CreationDate (D:") + 17;
  EXPECT_GT(at, 17);
  const QByteArray later = "20991231235959";
  for (qsizetype i = 0; i < later.size(); ++i)
    if (pdf[at + i] >= '0' && pdf[at + i] <= '9') pdf[at + i] = later[i];
  return pdf;
}

/// REF and NEW with a figure of every kind of outcome, sidecars shared, equal and differing.
struct EveryOutcome {
  QTemporaryDir dir;
  QString ref = dir.filePath(QStringLiteral("ref")), next = dir.filePath(QStringLiteral("new"));
  QString in(const QString& side, const char* name) const { return QDir(side).filePath(QString::fromLatin1(name)); }
  void both(const char* name, const QByteArray& a, const QByteArray& b) const {
    writeFileIn(in(ref, name), a);
    writeFileIn(in(next, name), b);
  }
  EveryOutcome() {
    const QByteArray grey = encodePng(filled(30, 20, Qt::gray));
    QImage dotted = filled(30, 20, Qt::gray);
    dotted.setPixelColor(4, 5, Qt::red);
    const QByteArray sameData = QJsonDocument(testing::sidecar({{"y", {1.0, 2.0}}})).toJson();
    const QByteArray otherData = QJsonDocument(testing::sidecar({{"y", {1.0, 2.5}}})).toJson();
    both("a-same.png", grey, grey);
    both("a-same.json", sameData, sameData);
    testing::writePdf(in(ref, "b-redrawn.pdf"), {Qt::white, Qt::blue, Qt::green});
    const QByteArray pdf = testing::fileBytes(in(ref, "b-redrawn.pdf")).value();
    both("b-redrawn.pdf", pdf, drawnLater(pdf));
    both("b-redrawn.json", sameData, sameData);
    both("c-redrawn-data.pdf", pdf, drawnLater(pdf));
    both("c-redrawn-data.json", sameData, otherData);
    testing::writePdf(in(ref, "d-page.pdf"), {Qt::white, Qt::blue, Qt::green});
    testing::writePdf(in(next, "d-page.pdf"), {Qt::white, Qt::red, Qt::green});
    testing::writePdf(in(ref, "e-pages.pdf"), {Qt::white, Qt::blue});
    testing::writePdf(in(next, "e-pages.pdf"), {Qt::white, Qt::blue, Qt::green});
    both("f-dot.png", grey, encodePng(dotted));
    both("f-dot.pdf", pdf, pdf);
    both("f-dot.json", sameData, otherData);  // one sidecar for the PNG and the PDF
    both("g-size.png", grey, encodePng(filled(30, 21, Qt::gray)));
    writeFileIn(in(ref, "h-missing.png"), grey);
    testing::writePdf(in(next, "i-extra.pdf"), {Qt::white, Qt::blue});
  }
};

TEST(ComparisonOutput, AnyNumberOfThreadsGivesTheSameTextJsonAndSummaryPage) {
  const EveryOutcome e;
  const auto outputs = [&](int threads) {
    CompareOptions options;
    options.threads = threads;
    const ComparisonSummary summary = compareInputs(e.ref, e.next, options, QString(), false);
    return std::vector<QByteArray>{comparisonText(summary, QStringLiteral("out"), QStringLiteral("out/index.html")).toUtf8(),
                                   QJsonDocument(comparisonJson(summary, QStringLiteral("out"), QStringLiteral("out/index.html"))).toJson(),
                                   summaryHtml(summary)};
  };
  const std::vector<QByteArray> one = outputs(1);
  for (const int threads : {2, 3, 4})
    for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(outputs(threads)[k], one[k]) << threads << " threads, output " << k;

  // Drawn again later: identical, every page of the size it is drawn at; with other data, every
  // page shown (with a thumbnail).
  const ComparisonSummary summary = compareInputs(e.ref, e.next, {}, QString(), false);
  const FigureFile drawn(e.in(e.ref, "b-redrawn.pdf"));
  for (const SummaryEntry& entry : summary.entries) {
    if (entry.path == QStringLiteral("b-redrawn.pdf")) {
      EXPECT_EQ(entry.status, SummaryEntry::Status::identical);
      ASSERT_EQ(entry.comparison->pages.size(), 3u);
      for (int i = 0; i < 3; ++i) {
        const PageComparison& page = entry.comparison->pages[static_cast<std::size_t>(i)];
        EXPECT_EQ(page.page, i + 1);
        EXPECT_EQ(page.pixels.newSize, drawn.page(i).size()) << i;
        EXPECT_EQ(page.pixels.referenceSize, drawn.page(i).size()) << i;
        EXPECT_TRUE(page.withinTolerance);
      }
      EXPECT_FALSE(entry.comparison->pages[0].images.thumbnail.isEmpty());
    }
    if (entry.path == QStringLiteral("c-redrawn-data.pdf")) {
      EXPECT_EQ(entry.status, SummaryEntry::Status::differs);
      for (const PageComparison& page : entry.comparison->pages) EXPECT_FALSE(page.images.thumbnail.isEmpty()) << page.page;
    }
  }
}

TEST(ComparisonOutput, OfSeveralFiguresThatCannotBeComparedTheFirstIsToldWithAnyThreads) {
  const EveryOutcome e;
  writeFileIn(e.in(e.next, "a-same.json"), "{not json");                            // a: its sidecar
  writeFileIn(e.in(e.next, "d-page.pdf"), "%PDF-1.4\n");                            // d: truncated
  writeFileIn(e.in(e.ref, "g-size.png"), encodePng(filled(30, 20, Qt::gray)).left(50));  // g: truncated
  const auto message = [&](int threads) {
    CompareOptions options;
    options.threads = threads;
    return testing::messageOf<InputError>([&] { compareInputs(e.ref, e.next, options, QString(), false); });
  };
  const QString first = message(1);
  EXPECT_TRUE(first.startsWith(e.in(e.next, "a-same.json") + QStringLiteral(": not a JSON document"))) << first.toStdString();
  for (const int threads : {2, 3, 4})
    for (int again = 0; again < 3; ++again) EXPECT_EQ(message(threads), first) << threads << " threads";
}

}  // namespace
}  // namespace koopinv::reports
