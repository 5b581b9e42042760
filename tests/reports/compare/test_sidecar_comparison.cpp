// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/sidecar_comparison: the data verdicts of two sidecars, the largest
// difference with its index and time, the series added, removed and recounted, NaN and -0,
// and the notes on the other fields.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonObject>

#include "reports/compare/sidecar_comparison.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::sidecar;

const std::vector<double> kT{0.0, 0.5, 1.0, 1.5};
const std::vector<double> kY{0.0, 0.25, 0.5, 0.75};

TEST(CompareSidecars, EqualSeriesAreIdenticalAndOtherFieldsAreNotes) {
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                           sidecar({{"default: t", kT}, {"default: y", kY}}, QStringLiteral("koopinv 0.2.0 (def)")),
                                           0.0);
  EXPECT_EQ(d.verdict, DataVerdict::identical);
  EXPECT_EQ(d.seriesCompared, 2);
  EXPECT_TRUE(d.differences.empty());
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].field, QStringLiteral("renderer"));
  EXPECT_EQ(d.notes[0].reference, QStringLiteral("\"koopinv 0.1.0 (abc)\""));
  EXPECT_EQ(d.notes[0].candidate, QStringLiteral("\"koopinv 0.2.0 (def)\""));
}

TEST(CompareSidecars, ALargestDifferenceIsFoundWithItsIndexAndTime) {
  std::vector<double> changed = kY;
  changed[1] += 1e-9;
  changed[2] -= 3e-6;
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                           sidecar({{"default: t", kT}, {"default: y", changed}}), 0.0);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 1u);
  const SeriesDifference& s = d.differences[0];
  EXPECT_EQ(s.name, QStringLiteral("default: y"));
  EXPECT_EQ(s.change, SeriesDifference::Change::values);
  EXPECT_EQ(s.index, 2);
  EXPECT_DOUBLE_EQ(s.maxAbsDifference, std::abs(changed[2] - kY[2]));
  EXPECT_EQ(s.referenceValue, 0.5);
  EXPECT_EQ(s.newValue, changed[2]);
  ASSERT_TRUE(s.t.has_value());
  EXPECT_EQ(*s.t, 1.0);
  EXPECT_EQ(s.differingValues, 2);

  // Within a stated tolerance: the same names and counts, every |a - b| <= it.
  const DataComparison loose = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                               sidecar({{"default: t", kT}, {"default: y", changed}}), 1e-5);
  EXPECT_EQ(loose.verdict, DataVerdict::withinTolerance);
  EXPECT_TRUE(loose.differences.empty());
  EXPECT_DOUBLE_EQ(loose.maxAbsDifference, std::abs(changed[2] - kY[2]));
}

TEST(CompareSidecars, AddedRemovedAndRecountedSeriesDiffer) {
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}, {"old", kY}}),
                                           sidecar({{"default: t", {0.0, 0.5, 1.0}}, {"default: y", kY}, {"new", kY}}), 1.0);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 3u);
  EXPECT_EQ(d.differences[0].name, QStringLiteral("default: t"));
  EXPECT_EQ(d.differences[0].change, SeriesDifference::Change::count);
  EXPECT_EQ(d.differences[0].referenceCount, 4);
  EXPECT_EQ(d.differences[0].newCount, 3);
  EXPECT_EQ(d.differences[1].change, SeriesDifference::Change::removed);
  EXPECT_EQ(d.differences[1].name, QStringLiteral("old"));
  EXPECT_EQ(d.differences[2].change, SeriesDifference::Change::added);
  EXPECT_EQ(d.differences[2].name, QStringLiteral("new"));
}

TEST(CompareSidecars, NanAgainstNanIsEqualAndNanAgainstANumberIsInfinitelyFar) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(compareSidecars(sidecar({{"y", {1.0, nan}}}), sidecar({{"y", {1.0, nan}}}), 0.0).verdict, DataVerdict::identical);
  const DataComparison d = compareSidecars(sidecar({{"y", {1.0, nan}}}), sidecar({{"y", {1.0, 2.0}}}), 1e300);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 1u);
  EXPECT_TRUE(std::isinf(d.differences[0].maxAbsDifference));
  EXPECT_EQ(d.differences[0].index, 1);
  // Signed zeros have other bytes but the same value: within tolerance, even at 0.
  EXPECT_EQ(compareSidecars(sidecar({{"y", {0.0}}}), sidecar({{"y", {-0.0}}}), 0.0).verdict, DataVerdict::withinTolerance);
}

TEST(CompareSidecars, NotesShowTheFieldsAsCompactJsonShortenedAndAbsent) {
  QJsonObject a = sidecar({{"y", kY}}), b = a;
  a[QStringLiteral("caption")] = QString(150, QLatin1Char('x'));
  b[QStringLiteral("caption")] = QString(150, QLatin1Char('y'));
  a[QStringLiteral("png_size")] = QJsonArray{1600, 1000};
  b[QStringLiteral("png_size")] = QJsonArray{800, 500.5};
  a[QStringLiteral("runs")] = QJsonArray{QJsonObject{{QStringLiteral("run_id"), 1}, {QStringLiteral("study"), QStringLiteral("paper")}}};
  b[QStringLiteral("alpha")] = 1e20;  // NEW's alone, sorted in among the reference's
  const DataComparison d = compareSidecars(a, b, 0.0);
  EXPECT_EQ(d.verdict, DataVerdict::identical);
  ASSERT_EQ(d.notes.size(), 4u);
  // The fields that explain a change of pixels first, then the others by name.
  EXPECT_EQ(d.notes[0].field, QStringLiteral("runs"));
  EXPECT_EQ(d.notes[0].reference, QStringLiteral("[{\"run_id\":1,\"study\":\"paper\"}]"));
  EXPECT_EQ(d.notes[0].candidate, QStringLiteral("(absent)"));
  EXPECT_EQ(d.notes[1].field, QStringLiteral("png_size"));
  EXPECT_EQ(d.notes[1].reference, QStringLiteral("[1600,1000]"));
  EXPECT_EQ(d.notes[1].candidate, QStringLiteral("[800,500.5]"));
  EXPECT_EQ(d.notes[2].field, QStringLiteral("alpha"));
  EXPECT_EQ(d.notes[2].reference, QStringLiteral("(absent)"));
  EXPECT_EQ(d.notes[2].candidate, QStringLiteral("1e+20"));
  EXPECT_EQ(d.notes[3].field, QStringLiteral("caption"));
  EXPECT_EQ(d.notes[3].reference, QLatin1Char('"') + QString(96, QLatin1Char('x')) + QStringLiteral("..."));
  EXPECT_EQ(d.notes[3].reference.size(), 100);
}

TEST(CompareSidecars, OneSidecarAgainstItselfIsWhatTwoCopiesOfItGive) {
  // Two series of one name, NaN and -0: the same verdict, count, differences and notes as two
  // copies decoded and compared value by value.
  const QJsonObject document = sidecar({{"default: t", kT}, {"default: y", {0.0, -0.0, std::nan(""), 1.0}}, {"default: y", kY}});
  const CheckedSidecar one(document, QStringLiteral("one"));
  const DataComparison itself = compareSidecars(one, one, 0.0);
  const DataComparison copies = compareSidecars(document, document, 0.0);
  EXPECT_EQ(itself.verdict, copies.verdict);
  EXPECT_EQ(itself.verdict, DataVerdict::identical);
  EXPECT_EQ(itself.seriesCompared, copies.seriesCompared);
  EXPECT_EQ(itself.seriesCompared, 3);
  EXPECT_EQ(itself.maxAbsDifference, copies.maxAbsDifference);
  EXPECT_EQ(itself.differences.size(), copies.differences.size());
  EXPECT_EQ(itself.notes.size(), copies.notes.size());
  EXPECT_EQ(itself.dataTolerance, copies.dataTolerance);
  // Decoded when asked for, once: the same values.
  ASSERT_EQ(one.series().size(), 3u);
  EXPECT_EQ(one.series()[2].name, QStringLiteral("default: y (2)"));
  EXPECT_TRUE(std::signbit(one.series()[1].values(1)));
}

}  // namespace
}  // namespace koopinv::reports
