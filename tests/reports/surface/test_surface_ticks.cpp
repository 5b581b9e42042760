// SPDX-License-Identifier: GPL-3.0-or-later
// The ticks of the surface figure (reports/surface/surface_ticks.h), without GL: golden ticks
// worked out by hand from the rules in the header, and properties over many ranges (in the
// range, increasing, evenly spaced at a nice step, labels that read back to their values).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QString>
#include <QStringList>

#include "reports/surface/surface_ticks.h"

namespace koopinv::reports::surface {
namespace {

/// The labels of `ticks`, joined by ", ".
std::string text(const std::vector<Tick>& ticks) {
  QStringList l;
  for (const Tick& t : ticks) l << t.label;
  return l.join(", ").toStdString();
}

void expectValues(const std::vector<Tick>& ticks, const std::vector<double>& values, double tolerance) {
  ASSERT_EQ(ticks.size(), values.size()) << text(ticks);
  for (std::size_t k = 0; k < values.size(); ++k) EXPECT_NEAR(ticks[k].value, values[k], tolerance) << k << ": " << text(ticks);
}

// Golden values: the step is the nice number (1, 2, 5 times a power of ten) nearest above
// (hi - lo) / target by the thresholds 1.5, 3 and 7, and the labels carry the step's decimals.
TEST(SurfaceTicks, LinearTicksAtNiceSteps) {
  // The report's axes: N over 2..60 (58 / 5 = 11.6 -> 10), dt over 0.05..1 (0.19 -> 0.2).
  expectValues(linearTicks(2.0, 60.0, 5), {10, 20, 30, 40, 50, 60}, 0.0);
  EXPECT_EQ(text(linearTicks(2.0, 60.0, 5)), "10, 20, 30, 40, 50, 60");
  expectValues(linearTicks(0.05, 1.0, 5), {0.2, 0.4, 0.6, 0.8, 1.0}, 1e-15);
  EXPECT_EQ(text(linearTicks(0.05, 1.0, 5)), "0.2, 0.4, 0.6, 0.8, 1.0");
  // 2 / 4 = 0.5 is a nice step itself; zero is "0.0", not "-0.0".
  EXPECT_EQ(text(linearTicks(-1.0, 1.0, 4)), "-1.0, -0.5, 0.0, 0.5, 1.0");
  // 1 / 5 = 0.2; the ends are ticks.
  expectValues(linearTicks(0.0, 1.0, 5), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}, 1e-15);
  // 0.07 / 5 = 0.014 -> 0.01: two decimals.
  EXPECT_EQ(text(linearTicks(0.0, 0.07, 5)), "0.00, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07");
  // 40 / 5 = 8 -> 10 (f >= 7).
  EXPECT_EQ(text(linearTicks(-3.0, 37.0, 5)), "0, 10, 20, 30");
  // Large and tiny numbers in 'g' format.
  EXPECT_EQ(text(linearTicks(0.0, 4e5, 4)), "0, 1e+05, 2e+05, 3e+05, 4e+05");
  EXPECT_EQ(text(linearTicks(0.0, 4e-5, 4)), "0, 1e-05, 2e-05, 3e-05, 4e-05");
}

TEST(SurfaceTicks, LinearTicksHoldTheirRules) {
  for (const double lo : {-7.3, -1.0, 0.0, 0.05, 2.0, 1234.5})
    for (const double span : {1e-3, 0.37, 1.0, 2.5, 58.0, 999.0})
      for (const int target : {4, 5}) {
        const double hi = lo + span;
        const std::vector<Tick> ticks = linearTicks(lo, hi, target);
        SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi) + ": " + text(ticks));
        ASSERT_GE(ticks.size(), 2u);
        EXPECT_LE(ticks.size(), static_cast<std::size_t>(2 * target + 1));
        const double step = ticks[1].value - ticks[0].value;
        const double magnitude = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
        const double mantissa = step / magnitude;
        EXPECT_TRUE(std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 || std::abs(mantissa - 5.0) < 1e-6)
            << "step " << step;
        for (std::size_t k = 0; k < ticks.size(); ++k) {
          EXPECT_GE(ticks[k].value, lo);
          EXPECT_LE(ticks[k].value, hi);
          if (k > 0) {
            EXPECT_NEAR(ticks[k].value - ticks[k - 1].value, step, 1e-9 * std::max(1.0, std::abs(hi)));
          }
          EXPECT_NEAR(ticks[k].label.toDouble(), ticks[k].value, 1e-9 * std::max(1.0, std::abs(hi))) << ticks[k].label.toStdString();
          EXPECT_FALSE(ticks[k].label.startsWith("-0") && ticks[k].label.toDouble() == 0.0) << ticks[k].label.toStdString();
        }
        // A nice step leaves less than one step unticked at either end.
        EXPECT_LT(ticks.front().value - lo, step * (1.0 + 1e-9));
        EXPECT_LT(hi - ticks.back().value, step * (1.0 + 1e-9));
      }
}

TEST(SurfaceTicks, LogTicksAtDecades) {
  // The report's z: 1e-6 up to just below 1, six decades, every one ticked.
  const std::vector<Tick> report = logTicks(-6.0, std::log10(0.95));
  EXPECT_EQ(text(report), "1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1");
  expectValues(report, {-6, -5, -4, -3, -2, -1}, 0.0);
  EXPECT_EQ(text(logTicks(-3.0, 0.0)), "1e-3, 1e-2, 1e-1, 1");
  EXPECT_EQ(text(logTicks(1.0, 3.0)), "1e1, 1e2, 1e3");
  // 21 decades: every 3rd (the first stride that leaves at most 7 ticks), at multiples of 3.
  EXPECT_EQ(text(logTicks(-20.0, 0.0)), "1e-18, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 1");
  // 100 decades: every 20th.
  EXPECT_EQ(text(logTicks(-100.0, 0.0)), "1e-100, 1e-80, 1e-60, 1e-40, 1e-20, 1");
}

TEST(SurfaceTicks, LogTicksBetweenDecades) {
  // Fewer than 3 decades in the range: 1 and 3 times a decade when that gives 3 ticks ...
  EXPECT_EQ(text(logTicks(std::log10(2.0), std::log10(50.0))), "3, 1e1, 3e1");
  // ... else 1, 2 and 5 ...
  EXPECT_EQ(text(logTicks(std::log10(0.15), std::log10(1.2))), "2e-1, 5e-1, 1");
  // ... else 1 to 9 ...
  EXPECT_EQ(text(logTicks(std::log10(1.5), std::log10(4.0))), "2, 3, 4");
  EXPECT_EQ(text(logTicks(std::log10(0.45), std::log10(1.05))), "5e-1, 6e-1, 7e-1, 8e-1, 9e-1, 1");
  // ... and two ticks of 1 to 9 are kept when nothing gives three.
  EXPECT_EQ(text(logTicks(std::log10(0.55), std::log10(0.75))), "6e-1, 7e-1");
  // Less than one step of 1 to 9: plain numbers, linear ticks of 10^lo .. 10^hi.
  const std::vector<Tick> plain = logTicks(std::log10(1.1), std::log10(1.3));
  EXPECT_EQ(text(plain), "1.10, 1.15, 1.20, 1.25, 1.30");
  expectValues(plain, {std::log10(1.1), std::log10(1.15), std::log10(1.2), std::log10(1.25), std::log10(1.3)}, 1e-12);
}

TEST(SurfaceTicks, LogTicksHoldTheirRules) {
  for (const double lo : {-9.7, -6.0, -3.2, -0.5, 0.0, 0.3, 2.0})
    for (const double span : {0.02, 0.1, 0.4, 1.0, 1.7, 2.5, 4.0, 9.0, 30.0}) {
      const double hi = lo + span;
      const std::vector<Tick> ticks = logTicks(lo, hi);
      SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi) + ": " + text(ticks));
      ASSERT_GE(ticks.size(), 2u);
      EXPECT_LE(ticks.size(), 11u);
      for (std::size_t k = 0; k < ticks.size(); ++k) {
        EXPECT_GE(ticks[k].value, lo);
        EXPECT_LE(ticks[k].value, hi);
        if (k > 0) {
          EXPECT_GT(ticks[k].value, ticks[k - 1].value);
        }
        // The label is the number the tick stands for: its log10 is the tick's value.
        EXPECT_NEAR(std::log10(ticks[k].label.toDouble()), ticks[k].value, 1e-9) << ticks[k].label.toStdString();
      }
    }
}

}  // namespace
}  // namespace koopinv::reports::surface
