// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file cost.h
/// What a case will cost before it runs: the experiments it simulates, the memory it needs while
/// runCase computes it on a pool of `threads` threads (study.h, identification.h), the memory its
/// results hold and the bytes the run database stores for them. Closed forms in the sizes of the
/// case; nothing is simulated or allocated.
///
/// | symbol | meaning                                                                     |
/// |--------|-----------------------------------------------------------------------------|
/// | p      | 2N + r, the basis functions (rows of O)                                     |
/// | J      | identification.samples.count                                                |
/// | E      | experiments per repetition: p (per-basis), 1 + r or 1 (shifted)             |
/// | c      | repetitions simulated: M with a disturbance, else 1                         |
/// | L      | grid points of one experiment: lastStep() + 1                               |
/// | R      | readings per experiment: J (per-basis), at most J (2N + r + 2) (shifted)    |
/// | H      | tracking.horizon / step + 1, the grid points of a tracking run              |
/// | Q      | test references                                                             |
/// | T      | threads; b = experimentBlockRows, B = ceil(E / b) blocks, F = repetitionsInFlight |
///
/// In doubles (8 bytes each), the peak of the three phases of runCase:
///
///     identification   k p J                                     O (k = 1; a nest: below)
///                    + min(T, B) (b L + L + b s + F b J)          inputs of a block in flight,
///                                                                its transient, its O^m
///                    + min(T, B F) (2 b R + 2 b n + 3 b + R)      simulateBatch buffers
///     fit              p J + 4 a q + 4 q^2  (a = max(p, J), q = min(p, J))   O and its SVD
///                    (+ 2 a q for a ridge fit, + a q more for holdout)
///     tracking         min(T, Q) (H + 2 N s + p (k + 1) + 8 H)   y_d on the shifted grid, a
///                                                                chunk of k grid points of Phi,
///                                                                the input and the simulation
///     results          Q (5 H + p + q)                           series, K, singular values
///
/// A nest of k cases that differ only in M (runNest, study.h) simulates the experiments of its
/// largest M once, c = that M: the identification above with that c and k means of p x J, then
/// the fits and tracking of min(T, k) members at once, each at most at its own peak (the larger
/// of fit and tracking above), while the other means wait:
///
///     after O          (k - 1) p J + min(T, k) max_members max(fit, tracking)
///
/// the working memory is the larger of identification and that; the results and stored bytes
/// are the members' summed, the experiment-steps c E L + sum_members Q H.
///
/// Each term is a function of the study-file fields; `field` names the one that makes the
/// largest term large. Terms are compared in doubles: a memory term by the doubles it holds, the
/// simulation by the grid points it steps (c E L + Q H). Within a term that is a product of
/// factors, the factor furthest above its value in the paper's nominal case (42 experiments,
/// M = 1, 10,001 grid points, J = 100, one test reference) names the field.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/study.h"

namespace koopinv {

struct CaseCost {
  std::int64_t experiments = 0;      ///< plant experiments (M x experiments per repetition; 0 for baselines)
  std::int64_t experimentSteps = 0;  ///< grid points simulated, summed over experiments (c E L) and tracking runs (Q H)
  std::int64_t workingBytes = 0;     ///< peak transient memory while the case is computed with `threads` threads
  std::int64_t resultBytes = 0;      ///< memory held by its CaseResults after it finished
  std::int64_t storedBytes = 0;      ///< bytes the database stores for its entries with series (approx.)
  std::int64_t storedSeriesBytes = 0;  ///< of those, the five tracking series of every test reference
  std::string field;                 ///< the study-file field that drives the largest term
  std::string driver;                ///< that term in words, e.g. "200001 experiments x 10001 steps"
};

/// The cost of runCase(spec, seed, pool) with a pool of `threads` threads (1 or less: on the
/// caller). Requires gridProblems(spec) to be empty (the grid relations give the sizes); throws
/// std::invalid_argument otherwise.
CaseCost estimateCaseCost(const CaseSpec& spec, int threads);

/// The cost of runNest(cases, nest, seed, pool) with a pool of `threads` threads: `experiments`
/// and `experimentSteps` count what the nest simulates (its largest M once); the working memory
/// is the nest's; results and stored bytes are its members' summed. A nest of one case is
/// estimateCaseCost. Throws std::invalid_argument when a member has gridProblems or the cases are
/// not one nest.
CaseCost estimateNestCost(const std::vector<CaseSpec>& cases, const std::vector<std::size_t>& nest, int threads);

}  // namespace koopinv
