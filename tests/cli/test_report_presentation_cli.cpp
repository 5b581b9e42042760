// SPDX-License-Identifier: GPL-3.0-or-later
// What a report says beyond its numbers comes from the study's "report" member: the paper's
// captions and claims for the built-in paper studies, a user's own for a study that sets them,
// none for a study without. Runs stored by a koopinv from before the member existed (their
// study documents lack it) are drawn as they were then: a database made by that koopinv is
// rendered here and its figures held against the golden ones.

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonObject>
#include <QFile>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/qt_print.h"

namespace koopinv::testing {
namespace {

const QString kGolden = QStringLiteral(KOOPINV_SOURCE_DIR "/assets/golden/paper-1");
/// `koopinv run paper --seed 1 --db F --no-report` of the koopinv at ab727b8 (schema 2; its
/// study documents have no "report" member; assets/golden/README.md).
const QString kOlderDatabase = QStringLiteral(KOOPINV_SOURCE_DIR "/assets/golden/paper-1-runs-ab727b8.sqlite");

Outcome ok(const QString& dir, const QStringList& arguments) {
  const Outcome outcome = koopinvIn(dir, arguments);
  EXPECT_EQ(outcome.exitCode, 0) << arguments.join(QLatin1Char(' ')).toStdString() << "\n" << outcome.err.toStdString();
  return outcome;
}

/// The text of a PDF in drawing order, white space folded (a table cell may wrap over lines).
QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

/// The text of a PDF in drawing order, white space folded (a table cell may wrap over lines).
QString text(const QString& pdf) { return pageTexts(pdf, TextLayout::drawn).join(QLatin1Char(' ')).simplified(); }

TEST(ReportPresentation, ADatabaseFromBeforeTheReportMemberIsDrawnAsItWas) {
  const QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("older.sqlite"));
  ASSERT_TRUE(QFile::copy(kOlderDatabase, db));
  const Outcome stored = ok(dir.path(), {QStringLiteral("runs"), QStringLiteral("show"), QStringLiteral("2"), QStringLiteral("--db"), db});
  ASSERT_FALSE(stored.out.contains("\"report\"")) << "the fixture must be a document without the member";

  // The figures: the golden ones, pixels within the default tolerance and data identical.
  ok(dir.path(), {QStringLiteral("report"), QStringLiteral("1"), QStringLiteral("2"), QStringLiteral("3"), QStringLiteral("--format"),
                  QStringLiteral("png"), QStringLiteral("--db"), db, QStringLiteral("--out"), dir.filePath(QStringLiteral("png"))});
  const Outcome compared = koopinvIn(dir.path(), {QStringLiteral("compare"), kGolden, dir.filePath(QStringLiteral("png/paper-1")),
                                                  QStringLiteral("--out"), dir.filePath(QStringLiteral("compare"))});
  EXPECT_EQ(compared.exitCode, 0) << compared.out.toStdString();

  // The paper's captions, claims and note, as a report of that koopinv had them.
  ok(dir.path(), {QStringLiteral("report"), QStringLiteral("1"), QStringLiteral("2"), QStringLiteral("3"), QStringLiteral("--format"),
                  QStringLiteral("pdf"), QStringLiteral("--db"), db, QStringLiteral("--out"), dir.filePath(QStringLiteral("pdf"))});
  const QString report = text(dir.filePath(QStringLiteral("pdf/paper-1/report.pdf")));
  for (const char* expected : {"After the paper's Figure 1: y, its noise-free part C x and y_d",
                               "After the paper's Figure 2: the tracking error", "After the paper's Figure 3: the noise-free tracking error",
                               "the paper's claim", "max error at most 1e-8 (exact data)", "error < 0.05 max |y_d| (Section V.B)",
                               "samples yes, noise-free yes, grid", "error falls as M grows (Theorem 2)", "For paper-disturbed, \"samples\""})
    EXPECT_TRUE(report.contains(QString::fromUtf8(expected))) << "report.pdf lacks: " << expected;
  // Stored before koopinv computed warnings (schema 2): their warnings are not known, not none;
  // and before it computed the input's metrics: n/a.
  EXPECT_TRUE(report.contains(QStringLiteral("1e-08 75.9 0 1.406e-11 not computed"))) << "no 'not computed' beside paper-nominal's case";
  EXPECT_TRUE(report.contains(QStringLiteral("Warnings not computed: run 1, 2, 3 were stored by a koopinv that did not compute warnings")))
      << report.right(3000).toStdString();
  EXPECT_TRUE(report.contains(QStringLiteral("0.05133 0.01893 0.004486 0.0467 n/a n/a"))) << "the input's metrics of paper-disturbed, seed 1";
  // The figure files carry the captions of the golden figures (compare notes a changed caption
  // but does not fail on it, so they are compared here).
  const QStringList sidecars = QDir(kGolden).entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name);
  ASSERT_GE(sidecars.size(), 10);
  for (const QString& name : sidecars)
    EXPECT_EQ(jsonObject(readFile(QDir(dir.filePath(QStringLiteral("pdf/paper-1"))).filePath(name)))[QStringLiteral("caption")],
              jsonObject(readFile(QDir(kGolden).filePath(name)))[QStringLiteral("caption")])
        << name.toStdString();

  // A new run of a study, against one stored before the member: how the report presents the
  // study is no parameter of it, so runs diff finds the two runs' parameters the same.
  ok(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--db"), db, QStringLiteral("--no-report")});
  const Outcome diff = ok(dir.path(), {QStringLiteral("runs"), QStringLiteral("diff"), QStringLiteral("2"), QStringLiteral("4"),
                                       QStringLiteral("--json"), QStringLiteral("--db"), db});
  EXPECT_EQ(jsonObject(diff.out)[QStringLiteral("parameters")].toArray(), QJsonArray()) << diff.out.toStdString();
}

/// A small study of the paper's plant: noise-free, 10 s of tracking.
QByteArray study(const QByteArray& report) {
  return R"({"name": "own", "plant": {"numerator": [1, 1, -2], "denominator": [1, 4, 5.5, 3.5, 1]}, "relative_degree": 2,
             "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.1}, "operator": {"N": 20, "dt": 0.5},
             "identification": {"samples": {"first": 50.5, "step": 0.5, "count": 100}},
             "tracking": {"horizon": 100})" +
         report + "}";
}

TEST(ReportPresentation, AStudyNamesItsOwnCaptionsAndClaimAndAStudyWithoutHasNone) {
  const QTemporaryDir dir;
  const QString own = dir.filePath(QStringLiteral("own.json")), plain = dir.filePath(QStringLiteral("plain.json"));
  for (const auto& [path, bytes] :
       {std::pair{own, study(R"(, "report": {"captions": {"tracking": "As in Smith (2020), Fig. 4"},
                                              "claim": {"kind": "max-error", "bound": 1e-3, "text": "error below 1e-3", "heading": "Smith's claim"},
                                              "note": "Smith measured on a rig."})")},
        std::pair{plain, study("")}}) {
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(bytes);
  }
  const QString db = dir.filePath(QStringLiteral("runs.sqlite"));
  ok(dir.path(), {QStringLiteral("run"), own, QStringLiteral("--db"), db, QStringLiteral("--out"), dir.filePath(QStringLiteral("a"))});
  ok(dir.path(), {QStringLiteral("run"), plain, QStringLiteral("--db"), db, QStringLiteral("--out"), dir.filePath(QStringLiteral("b"))});

  const QString withMember = text(dir.filePath(QStringLiteral("a/own-1/report.pdf")));
  EXPECT_TRUE(withMember.contains(QStringLiteral("As in Smith (2020), Fig. 4: y, its noise-free part"))) << withMember.toStdString();
  EXPECT_TRUE(withMember.contains(QStringLiteral("Smith's claim")));
  EXPECT_TRUE(withMember.contains(QStringLiteral("error below 1e-3")));
  EXPECT_TRUE(withMember.contains(QStringLiteral("error below 1e-3 holds")));  // noise-free: far below 1e-3
  EXPECT_TRUE(withMember.contains(QStringLiteral("Smith measured on a rig.")));
  EXPECT_FALSE(withMember.contains(QStringLiteral("the paper's")));
  EXPECT_FALSE(withMember.contains(QStringLiteral("report.claim"))) << "the member is not a setting";

  const QString without = text(dir.filePath(QStringLiteral("b/own-2/report.pdf")));
  EXPECT_FALSE(without.contains(QStringLiteral("claim"))) << "no claims column without a claim";
  EXPECT_FALSE(without.contains(QStringLiteral("After the paper")));
  EXPECT_TRUE(without.contains(QStringLiteral("y, its noise-free part C x and y_d (own, run 2")));
}

}  // namespace
}  // namespace koopinv::testing
