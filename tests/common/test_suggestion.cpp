// SPDX-License-Identifier: GPL-3.0-or-later
// common/suggestion.h: the edit distance and the closest name, as study-file keys, options and
// commands use them.

#include <gtest/gtest.h>

#include <QStringList>

#include "common/suggestion.h"

namespace koopinv {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(editDistance("", ""), 0);
  EXPECT_EQ(editDistance("samples", "samples"), 0);
  EXPECT_EQ(editDistance("", "abc"), 3);
  EXPECT_EQ(editDistance("sample", "samples"), 1);  // insertion
  EXPECT_EQ(editDistance("horizon", "horizn"), 1);  // deletion
  EXPECT_EQ(editDistance("step", "stop"), 1);       // substitution
  EXPECT_EQ(editDistance("smaples", "samples"), 1); // transposition: one edit, not two
  EXPECT_EQ(editDistance("kitten", "sitting"), 3);
  // Optimal string alignment: no substring is edited twice, so "ca" -> "abc" takes 3, not 2.
  EXPECT_EQ(editDistance("ca", "abc"), 3);
}

TEST(EditDistance, IsAMetricOnWords) {
  const QStringList words = {"", "a", "ab", "ba", "abc", "seed", "seeds", "speed", "horizon", "horizn", "N", "dt"};
  for (const QString& a : words) {
    EXPECT_EQ(editDistance(a, a), 0);
    for (const QString& b : words) {
      EXPECT_EQ(editDistance(a, b), editDistance(b, a)) << a.toStdString() << " " << b.toStdString();
      if (a != b) {
        EXPECT_GT(editDistance(a, b), 0);
      }
      EXPECT_LE(editDistance(a, b), std::max(a.size(), b.size()));
    }
  }
}

TEST(ClosestName, SuggestsANameOneOrTwoEditsAway) {
  const QStringList tracking = {"horizon", "divergence_bound", "disturbance", "window", "references"};
  EXPECT_EQ(closestName("horizn", tracking), QString("horizon"));
  EXPECT_EQ(closestName("windwo", tracking), QString("window"));
  EXPECT_EQ(closestName("refrences", tracking), QString("references"));
  EXPECT_EQ(closestName("sample", QStringList({"first", "samples", "step"})), QString("samples"));
  EXPECT_EQ(closestName("rn", QStringList({"run", "runs", "report"})), QString("run"));
}

TEST(ClosestName, IgnoresCaseAndTheDifferenceOfDashAndUnderscore) {
  const QStringList keys = {"horizon", "divergence_bound", "rank_threshold"};
  EXPECT_EQ(closestName("Horizon", keys), QString("horizon"));
  EXPECT_EQ(closestName("divergence-bound", keys), QString("divergence_bound"));
  EXPECT_EQ(closestName("RANK-THRESHOLD", keys), QString("rank_threshold"));
  EXPECT_EQ(closestName("a", QStringList({"A", "B", "C"})), QString("A"));  // however short
}

TEST(ClosestName, SuggestsNothingFarOrForANameThatExists) {
  // One edit turns any letter into any other: a one-letter name suggests no other.
  EXPECT_EQ(closestName("D", QStringList({"A", "B", "C", "numerator", "G", "x0"})), std::nullopt);
  EXPECT_EQ(closestName("T", QStringList({"N", "dt"})), std::nullopt);
  EXPECT_EQ(closestName("fly", QStringList({"run", "runs", "report", "compare", "db", "studies"})), std::nullopt);
  EXPECT_EQ(closestName("fast", QStringList({"seed", "seeds", "threads", "check", "json", "db", "force", "out"})), std::nullopt);
  EXPECT_EQ(closestName("figure-1", QStringList({"tracking", "error", "monte-carlo"})), std::nullopt);
  EXPECT_EQ(closestName("run", QStringList({"run", "runs"})), std::nullopt);
  EXPECT_EQ(closestName("x", QStringList()), std::nullopt);
}

TEST(ClosestName, TakesTheClosestAndOfEquallyCloseTheFirst) {
  EXPECT_EQ(closestName("seedz", QStringList({"speed", "seeds", "seed"})), QString("seeds"));  // 1 edit beats 2
  EXPECT_EQ(closestName("seedss", QStringList({"seeds", "speeds"})), QString("seeds"));
  EXPECT_EQ(closestName("abcd", QStringList({"abce", "abcf"})), QString("abce"));
}

}  // namespace
}  // namespace koopinv
