// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/update_plan: --update on real files: what is replaced (with a sidecar that
// changed, once for a PNG and a PDF of one stem), added and kept, the text printed before the
// copies, the copies made, and the JSON document.

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "reports/base/figure_export.h"
#include "reports/compare/update_plan.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::filled;
using testing::writeFileIn;

const QColor kGrey(128, 128, 128);  ///< 128 from black in every channel: an RMS of 128

QByteArray png(QColor colour) { return encodePng(filled(20, 10, colour)); }
QByteArray sidecarOf(double y) { return QJsonDocument(testing::sidecar({{"y", {y}}})).toJson(); }

struct Folders {
  QTemporaryDir dir;
  QString ref = dir.filePath(QStringLiteral("ref")), next = dir.filePath(QStringLiteral("new"));
  QString inRef(const QString& path) const { return QDir(ref).filePath(path); }
  QString inNew(const QString& path) const { return QDir(next).filePath(path); }
};

ComparisonSummary compared(const QString& ref, const QString& next) {
  CompareOptions options;
  options.keepImages = false;  // as --update compares
  return compareInputs(ref, next, options, QString(), true);
}

QStringList copiesOf(const UpdatePlan& plan) {
  QStringList copies;
  for (const Replacement& r : plan.copies) copies << r.from + QStringLiteral(" -> ") + r.to;
  return copies;
}

/// a.png differs with its data; f.png differs by its pixels alone; b.png is the same; c.png is
/// gone from NEW; d/e.png is new.
void makeFolders(const Folders& f) {
  writeFileIn(f.inRef(QStringLiteral("a.png")), png(kGrey));
  writeFileIn(f.inRef(QStringLiteral("a.json")), sidecarOf(1.0));
  writeFileIn(f.inNew(QStringLiteral("a.png")), png(Qt::black));
  writeFileIn(f.inNew(QStringLiteral("a.json")), sidecarOf(2.0));
  for (const QString& side : {f.ref, f.next}) {
    writeFileIn(QDir(side).filePath(QStringLiteral("b.png")), png(kGrey));
    writeFileIn(QDir(side).filePath(QStringLiteral("b.json")), sidecarOf(3.0));
    writeFileIn(QDir(side).filePath(QStringLiteral("f.json")), sidecarOf(4.0));
  }
  writeFileIn(f.inRef(QStringLiteral("f.png")), png(kGrey));
  writeFileIn(f.inNew(QStringLiteral("f.png")), png(Qt::black));
  writeFileIn(f.inRef(QStringLiteral("c.png")), png(kGrey));
  writeFileIn(f.inNew(QStringLiteral("d/e.png")), png(kGrey));
  writeFileIn(f.inNew(QStringLiteral("d/e.json")), sidecarOf(5.0));
}

TEST(PlanUpdate, ReplacesWhatDiffersAddsWhatIsNewAndKeepsWhatIsGone) {
  const Folders f;
  makeFolders(f);
  const ComparisonSummary summary = compared(f.ref, f.next);
  const UpdatePlan plan = planUpdate(summary);
  EXPECT_EQ(copiesOf(plan), (QStringList{f.inNew(QStringLiteral("a.png")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("a.png")),
                                         f.inNew(QStringLiteral("a.json")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("a.json")),
                                         f.inNew(QStringLiteral("f.png")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("f.png")),
                                         f.inNew(QStringLiteral("d/e.png")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("d/e.png")),
                                         f.inNew(QStringLiteral("d/e.json")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("d/e.json"))}));
  const QString expected =
      QStringLiteral("comparing %1 (new) with %2 (reference): RMS tolerance 3, data tolerance 0\n").arg(f.next, f.ref) +
      QStringLiteral("2 of 5 figure(s) differ, 1 file(s) missing in NEW, 2 extra in NEW, 0 within tolerance, 1 identical\n") +
      QStringLiteral("replacing %1 by %2 (RMS 128 > 3; data differs)\n").arg(f.inRef(QStringLiteral("a.png")), f.inNew(QStringLiteral("a.png"))) +
      QStringLiteral("  and its sidecar %1 by %2\n").arg(f.inRef(QStringLiteral("a.json")), f.inNew(QStringLiteral("a.json"))) +
      QStringLiteral("replacing %1 by %2 (RMS 128 > 3)\n").arg(f.inRef(QStringLiteral("f.png")), f.inNew(QStringLiteral("f.png"))) +
      QStringLiteral("keeping %1: missing in NEW (not deleted)\n").arg(f.inRef(QStringLiteral("c.png"))) +
      QStringLiteral("adding %1 from %2 (missing in REF)\n").arg(f.inRef(QStringLiteral("d/e.png")), f.inNew(QStringLiteral("d/e.png"))) +
      QStringLiteral("  and its sidecar %1 by %2\n").arg(f.inRef(QStringLiteral("d/e.json")), f.inNew(QStringLiteral("d/e.json")));
  EXPECT_EQ(plan.text, expected);
  EXPECT_EQ(plan.done, QStringLiteral("replaced 5 file(s) in %1\n").arg(f.ref));
  EXPECT_EQ(plan.kept, QJsonArray{f.inRef(QStringLiteral("c.png"))});
  ASSERT_EQ(plan.replaced.size(), 3);
  EXPECT_EQ(plan.replaced[0].toObject(), (QJsonObject{{QStringLiteral("reference"), f.inRef(QStringLiteral("a.png"))},
                                                      {QStringLiteral("new"), f.inNew(QStringLiteral("a.png"))},
                                                      {QStringLiteral("sidecar"), f.inRef(QStringLiteral("a.json"))}}));
  EXPECT_FALSE(plan.replaced[1].toObject().contains(QStringLiteral("sidecar")));

  const QJsonObject json = updateJson(summary, plan);
  EXPECT_EQ(json[QStringLiteral("replaced")].toArray(), plan.replaced);
  EXPECT_EQ(json[QStringLiteral("kept")].toArray(), plan.kept);
  EXPECT_TRUE(json[QStringLiteral("differs")].toBool());
  EXPECT_EQ(json[QStringLiteral("figures")].toArray().size(), 5);
  EXPECT_TRUE(json[QStringLiteral("figures")][0][QStringLiteral("pages")][0][QStringLiteral("diff_image")].isNull());
  EXPECT_FALSE(json.contains(QStringLiteral("summary")));
}

TEST(ApplyUpdate, CopiesTheNewFilesOverTheReferencesAndDeletesNothing) {
  const Folders f;
  makeFolders(f);
  const QByteArray untouched = testing::fileBytes(f.inRef(QStringLiteral("f.json"))).value();
  applyUpdate(planUpdate(compared(f.ref, f.next)));
  for (const char* path : {"a.png", "a.json", "f.png", "d/e.png", "d/e.json", "b.png"})
    EXPECT_EQ(testing::fileBytes(f.inRef(QString::fromLatin1(path))), testing::fileBytes(f.inNew(QString::fromLatin1(path)))) << path;
  EXPECT_EQ(testing::fileBytes(f.inRef(QStringLiteral("f.json"))).value(), untouched);
  EXPECT_TRUE(QFileInfo::exists(f.inRef(QStringLiteral("c.png"))));
  // Now only the kept reference differs, and nothing is left to replace.
  const ComparisonSummary after = compared(f.ref, f.next);
  EXPECT_EQ(after.missingFiles, QStringList{QStringLiteral("c.png")});
  EXPECT_TRUE(after.extraFiles.isEmpty());
  const UpdatePlan again = planUpdate(after);
  EXPECT_TRUE(again.copies.empty());
  EXPECT_TRUE(again.done.isEmpty());
  EXPECT_TRUE(again.text.endsWith(QStringLiteral("keeping %1: missing in NEW (not deleted)\nnothing to replace: the references match\n")
                                      .arg(f.inRef(QStringLiteral("c.png")))))
      << again.text.toStdString();
}

TEST(PlanUpdate, APngAndAPdfOfOneStemCopyTheirSidecarOnce) {
  const Folders f;
  writeFileIn(f.inRef(QStringLiteral("fig.png")), png(kGrey));
  writeFileIn(f.inNew(QStringLiteral("fig.png")), png(Qt::black));
  testing::writePdf(f.inRef(QStringLiteral("fig.pdf")), {Qt::white, kGrey});
  testing::writePdf(f.inNew(QStringLiteral("fig.pdf")), {Qt::white, Qt::black});
  writeFileIn(f.inRef(QStringLiteral("fig.json")), sidecarOf(1.0));
  writeFileIn(f.inNew(QStringLiteral("fig.json")), sidecarOf(2.0));
  const UpdatePlan plan = planUpdate(compared(f.ref, f.next));
  EXPECT_EQ(copiesOf(plan), (QStringList{f.inNew(QStringLiteral("fig.pdf")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("fig.pdf")),
                                         f.inNew(QStringLiteral("fig.json")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("fig.json")),
                                         f.inNew(QStringLiteral("fig.png")) + QStringLiteral(" -> ") + f.inRef(QStringLiteral("fig.png"))}));
  EXPECT_TRUE(plan.text.contains(QStringLiteral("replacing %1 by %2 (page 2: RMS ").arg(f.inRef(QStringLiteral("fig.pdf")), f.inNew(QStringLiteral("fig.pdf")))))
      << plan.text.toStdString();
  EXPECT_EQ(plan.text.count(QStringLiteral("and its sidecar")), 1) << plan.text.toStdString();
}

TEST(PlanUpdate, AReferenceFileThatDoesNotExistYetIsAdded) {
  const Folders f;
  writeFileIn(f.inNew(QStringLiteral("fig1.png")), png(kGrey));
  writeFileIn(f.inNew(QStringLiteral("fig1.json")), sidecarOf(1.0));
  const QString fresh = f.dir.filePath(QStringLiteral("fresh/sub/fig.png"));
  const UpdatePlan plan = planUpdate(compared(fresh, f.inNew(QStringLiteral("fig1.png"))));
  EXPECT_EQ(copiesOf(plan), (QStringList{f.inNew(QStringLiteral("fig1.png")) + QStringLiteral(" -> ") + fresh,
                                         f.inNew(QStringLiteral("fig1.json")) + QStringLiteral(" -> ") + f.dir.filePath(QStringLiteral("fresh/sub/fig.json"))}));
  applyUpdate(plan);
  EXPECT_EQ(testing::fileBytes(fresh), testing::fileBytes(f.inNew(QStringLiteral("fig1.png"))));
  EXPECT_EQ(testing::fileBytes(f.dir.filePath(QStringLiteral("fresh/sub/fig.json"))), testing::fileBytes(f.inNew(QStringLiteral("fig1.json"))));
}

}  // namespace
}  // namespace koopinv::reports
