// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_ticks.h
/// The ticks of the surface figure's axes (internal to reports/surface), GL-free: "nice" linear
/// ticks at 1, 2 or 5 times a power of ten, and the ticks of a log axis at decades (labels like
/// 1e-5), each with its label.
///
/// A tick's value is in display units: log10(z) for a log z axis. Ticks are in increasing
/// order and lie in [lo, hi] (a tick within rounding of an end is clamped onto it).

#include <vector>

#include <QString>

namespace koopinv::reports::surface {

struct Tick {
  double value;
  QString label;
};

/// Ticks over [lo, hi] at multiples of the "nice" step (1, 2 or 5 times a power of ten) that
/// gives about `target` intervals, labelled with as many decimals as the step needs.
std::vector<Tick> linearTicks(double lo, double hi, int target);

/// Ticks of a log axis over [lo, hi] in log10 units: at decades (every 2nd, 3rd, 5th, ...
/// decade when there are many), or when fewer than 3 decades lie in the range at 1 and 3, 1, 2
/// and 5, or 1 to 9 times a decade, and plain numbers as the last resort.
std::vector<Tick> logTicks(double lo, double hi);

}  // namespace koopinv::reports::surface
