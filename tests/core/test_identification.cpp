// SPDX-License-Identifier: GPL-3.0-or-later
// The experiments and their Monte Carlo averaging (identification.h): nesting of the averages,
// the central-difference stencils and the shifted design's one long experiment, and noise-free
// identification of the paper's study against the analytic minimum-norm K.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using Complex = std::complex<double>;

/// The analytic minimum-norm K of the paper's noise-free study. In steady state basis function
/// i is Im(c_i e^(j w t)) (shift d: c = e^(-j w d dt); derivative of order q: c = (j w)^q) and
/// the plant's response to it is Im(G(j w) c_i e^(j w t)); tracking sin(w t) needs
/// sum_i K_i c_i = 1 / G(j w): two real equations P K = b. Minimum norm: K = P^T (P P^T)^-1 b.
Eigen::VectorXd analyticMinimumNormK(const CaseSpec& spec) {
  const double w = spec.reference.components.at(0).frequency;
  const OperatorShape shape{spec.op.N, spec.op.dt, spec.relativeDegree};
  Eigen::MatrixXd P(2, shape.size());
  for (int i = 0; i < shape.size(); ++i) {
    const Complex c = i < 2 * shape.N ? std::exp(Complex(0.0, -w * shape.shiftOf(i) * shape.dt))
                                      : std::pow(Complex(0.0, w), i - 2 * shape.N + 1);
    P(0, i) = c.real();
    P(1, i) = c.imag();
  }
  const Complex inverse = 1.0 / testing::transferFunction(spec.plant, Complex(0.0, w));
  const Eigen::Vector2d b(inverse.real(), inverse.imag());
  const Eigen::Matrix2d PPt = P * P.transpose();  // 2 x 2, well conditioned (cond ~ 1.5)
  return P.transpose() * PPt.partialPivLu().solve(b);
}

TEST(Identification, NoiseFreeIdentificationReproducesAnalyticMinimumNormK) {
  const CaseSpec spec = testing::paperCase();
  const CaseResult result = runCase(spec, 1).front();
  EXPECT_EQ(result.fit.rank, 2);  // every shifted sine lies in span{sin, cos}
  EXPECT_EQ(result.experiments, 42);
  const Eigen::VectorXd expected = analyticMinimumNormK(spec);
  ASSERT_EQ(result.fit.K.size(), expected.size());
  // The data differ from the steady-state model by the transient (e^(-0.5 * 50.5) ~ 1e-11) and
  // by the first-order hold of a sampled sine (~ w^2 h^2 / 12 = 8e-8 relative): 1e-6 relative.
  EXPECT_LT((result.fit.K - expected).norm(), 1e-6 * expected.norm());
  // The model is exact up to those effects, so the fit is too.
  EXPECT_LT(result.fit.residual, 1e-6);
}

TEST(Identification, IdentifiedInputIsInverseOfPlantAtReferenceFrequency) {
  const CaseSpec spec = testing::paperCase();
  const Complex inverse = 1.0 / testing::transferFunction(spec.plant, Complex(0.0, 0.1));
  const double amplitude = std::abs(inverse), phase = std::arg(inverse);
  // The constants quoted in the documentation, to their 6 printed digits (half a unit of the
  // last digit).
  EXPECT_NEAR(amplitude, 0.509272, 5e-7);
  EXPECT_NEAR(phase, -2.694652, 5e-7);

  const CaseResult result = runCase(spec, 1).front();
  const Tracking& tr = result.tracking;
  const Eigen::Index begin = wholeSteps(50.5, 0.01), end = wholeSteps(100.0, 0.01);
  ASSERT_EQ(tr.u.size(), end + 1);
  double worst = 0.0;
  for (Eigen::Index k = begin; k <= end; ++k)
    worst = std::max(worst, std::abs(tr.u(k) - amplitude * std::sin(0.1 * tr.t(k) + phase)));
  // u = <K, Phi> = Im(sum K_i c_i e^(j w t)), so the error is that of K's two constraints:
  // 1e-6 relative, as for K.
  EXPECT_LT(worst, 1e-6 * amplitude);
}

TEST(Identification, MonteCarloAveragesAreNested) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.2, 0.2, 0.01};
  ExperimentPlan plan = experimentPlan(spec);
  const Eigen::MatrixXd basis =
      basisOnGrid(spec.reference, plan.shape, plan.step, plan.dtSteps, plan.sampleSteps.back());
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const std::uint64_t seed = 7;

  std::vector<Eigen::MatrixXd> repetitions;
  for (int m = 0; m < 5; ++m)
    repetitions.push_back(measureOutputs(spec.plant, disc, basis, plan, seed, m));
  ASSERT_EQ(repetitions[0].rows(), 42);
  ASSERT_EQ(repetitions[0].cols(), 100);
  EXPECT_GT((repetitions[1] - repetitions[0]).cwiseAbs().maxCoeff(), 1e-3);  // fresh noise

  plan.repetitions = 1;
  EXPECT_TRUE(testing::sameBits(averagedOutputs(spec.plant, disc, basis, plan, seed), repetitions[0]));

  plan.repetitions = 5;
  Eigen::MatrixXd mean = repetitions[0];
  for (int m = 1; m < 5; ++m) mean += repetitions[static_cast<std::size_t>(m)];
  mean /= 5.0;
  // The same sum in the same order gives the same bits; 1e-15 (a few ulps of entries of size
  // ~ 2) leaves the core free to sum in another order.
  EXPECT_LT((averagedOutputs(spec.plant, disc, basis, plan, seed) - mean).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Identification, NoiseFreeRepetitionsAreNotAveraged) {
  const CaseSpec spec = testing::paperCase();
  ExperimentPlan plan = experimentPlan(spec);
  const Eigen::MatrixXd basis =
      basisOnGrid(spec.reference, plan.shape, plan.step, plan.dtSteps, plan.sampleSteps.back());
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const Eigen::MatrixXd once = averagedOutputs(spec.plant, disc, basis, plan, 1);
  plan.repetitions = 10;
  EXPECT_TRUE(testing::sameBits(averagedOutputs(spec.plant, disc, basis, plan, 1), once));
  plan.repetitions = 0;
  EXPECT_THROW(averagedOutputs(spec.plant, disc, basis, plan, 1), std::invalid_argument);
  plan.repetitions = 1;
  const Discretisation other = discretise(spec.plant, plan.step, Hold::zoh);
  EXPECT_THROW(averagedOutputs(spec.plant, other, basis, plan, 1), std::invalid_argument);
}

}  // namespace
}  // namespace koopinv

namespace koopinv {
namespace {

TEST(CentralDifferences, WeightsAreTheClassicalStencils) {
  const std::vector<double> d1 = centralDifferenceWeights(1), d2 = centralDifferenceWeights(2);
  const std::vector<double> d3 = centralDifferenceWeights(3), d4 = centralDifferenceWeights(4);
  const auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-14) return false;  // exact rationals up to round-off
    return true;
  };
  EXPECT_TRUE(near(d1, {-0.5, 0.0, 0.5}));
  EXPECT_TRUE(near(d2, {1.0, -2.0, 1.0}));
  EXPECT_TRUE(near(d3, {-0.5, 1.0, 0.0, -1.0, 0.5}));
  EXPECT_TRUE(near(d4, {1.0, -4.0, 6.0, -4.0, 1.0}));
  EXPECT_THROW(centralDifferenceWeights(0), std::invalid_argument);
}

/// The paper's case trained on a rich multisine, so O has full rank.
CaseSpec richCase() {
  CaseSpec spec = testing::paperCase();
  spec.op.N = 5;
  spec.identification.reference = Reference::schroederMultisine(0.02, 6.0, 40, 0.15);
  spec.identification.samples = SampleSpec{20.25, 0.25, 120};
  spec.identification.rankThreshold = 1e-12;
  return spec;
}

TEST(ShiftedDesign, RowsAreTheShiftedResponseOfOneLongExperiment) {
  CaseSpec spec = richCase();
  spec.identification.design = Design::shifted;
  const ExperimentPlan plan = experimentPlan(spec);
  EXPECT_EQ(plan.experiments(), 3);
  EXPECT_EQ(plan.lastStep(), 2025 + 119 * 25 + 4 * 50);  // t_J + (N - 1) dt
  const Eigen::MatrixXd inputs = experimentInputs(*spec.identification.reference, plan);
  ASSERT_EQ(inputs.rows(), 3);  // y_d, y_d', y_d''
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const Eigen::MatrixXd O = measureOutputs(spec.plant, disc, inputs, plan, 1, 0);

  // The long experiment itself, read on the whole grid.
  BatchRequest request;
  const Eigen::MatrixXd u = inputs.topRows(1);
  request.inputs = &u;
  request.steps = plan.lastStep();
  for (Eigen::Index k = 0; k <= request.steps; ++k) request.recordAt.push_back(k);
  request.divergenceBound = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd y = simulateBatch(spec.plant, disc, request).measured;
  for (int i = 0; i < 10; ++i)
    for (Eigen::Index j = 0; j < 120; ++j)
      EXPECT_EQ(O(i, j), y(0, plan.sampleSteps[static_cast<std::size_t>(j)] - (i - 4) * 50)) << i << ", " << j;

  // And the per-basis O agrees up to the start transients (e^(-0.5 (20.25 - 5 * 0.5)) ~ 1e-4
  // of the response at the earliest reading; 1e-3 of max |O| bounds it).
  CaseSpec perBasis = richCase();
  const ExperimentPlan basisPlan = experimentPlan(perBasis);
  EXPECT_EQ(basisPlan.experiments(), 12);
  const Eigen::MatrixXd reference =
      measureOutputs(perBasis.plant, disc, experimentInputs(*perBasis.identification.reference, basisPlan), basisPlan, 1, 0);
  EXPECT_LT((O - reference).cwiseAbs().maxCoeff(), 1e-3 * reference.cwiseAbs().maxCoeff());
}

TEST(ShiftedDesign, FiniteDifferencesNeedOneExperimentAndApproximateTheDerivativeRows) {
  CaseSpec spec = richCase();
  spec.identification.design = Design::shifted;
  const ExperimentPlan withExperiments = experimentPlan(spec);
  spec.identification.derivatives = DerivativeSource::finite_difference;
  const ExperimentPlan withDifferences = experimentPlan(spec);
  EXPECT_EQ(withDifferences.experiments(), 1);
  const Discretisation disc = discretise(spec.plant, withExperiments.step, withExperiments.hold);
  const Reference& training = *spec.identification.reference;
  const Eigen::MatrixXd a = measureOutputs(spec.plant, disc, experimentInputs(training, withExperiments), withExperiments, 1, 0);
  const Eigen::MatrixXd b = measureOutputs(spec.plant, disc, experimentInputs(training, withDifferences), withDifferences, 1, 0);
  EXPECT_TRUE(testing::sameBits(a.topRows(10), b.topRows(10)));  // the shift rows are the same readings
  // Central differences err by ~ (w h)^2 / 6 relative at the top tone w = 6 (h = 0.01): 6e-4
  // of the row's size for the first, twice that for the second derivative; 5e-3 bounds both.
  for (int row = 10; row < 12; ++row)
    EXPECT_LT((a.row(row) - b.row(row)).cwiseAbs().maxCoeff(), 5e-3 * a.row(row).cwiseAbs().maxCoeff()) << row;
}

TEST(Identification, MeasuredReadingsAreAveragedAsSimulatedOnesAre) {
  // The average of repetitions given as readings (as koopinv identify reads them from files)
  // is the simulated average, bit for bit: one assembly and one Monte Carlo mean serve both.
  for (const Design design : {Design::per_basis, Design::shifted}) {
    CaseSpec spec = testing::paperCase();
    spec.identification.disturbance = Disturbance{0.2, 0.2, 0.01};
    spec.identification.repetitions = 3;
    spec.identification.design = design;
    spec.identification.settle = 20.0;
    const ExperimentPlan plan = experimentPlan(spec);
    const Eigen::MatrixXd inputs = experimentInputs(spec.reference, plan);
    const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
    const std::uint64_t seed = 11;
    std::vector<int> asked;
    const Eigen::MatrixXd fromReadings = averagedOutputs(plan, 3, [&](int m) {
      asked.push_back(m);
      return simulateReadings(spec.plant, disc, inputs, plan, seed, m, readingSteps(plan));
    });
    EXPECT_EQ(asked, (std::vector<int>{0, 1, 2})) << "each repetition once, in order";
    EXPECT_TRUE(testing::sameBits(fromReadings, averagedOutputs(spec.plant, disc, inputs, plan, seed)));
    // One repetition is that repetition's O; readings of the wrong shape are refused.
    EXPECT_TRUE(testing::sameBits(averagedOutputs(plan, 1, [&](int m) { return simulateReadings(spec.plant, disc, inputs, plan, seed, m, readingSteps(plan)); }),
                                  measureOutputs(spec.plant, disc, inputs, plan, seed, 0)));
    EXPECT_THROW(averagedOutputs(plan, 1, [](int) { return Eigen::MatrixXd(Eigen::MatrixXd::Zero(1, 1)); }), std::invalid_argument);
    EXPECT_THROW(averagedOutputs(plan, 0, [](int) { return Eigen::MatrixXd(); }), std::invalid_argument);
  }
}

TEST(Identification, DesiredOutputsAreTheTrainingReferenceAtTheSampleTimes) {
  const CaseSpec spec = testing::paperCase();
  const ExperimentPlan plan = experimentPlan(spec);
  const Eigen::RowVectorXd Od = desiredOutputs(spec.reference, plan);
  ASSERT_EQ(Od.size(), 100);
  for (Eigen::Index j = 0; j < Od.size(); ++j)  // Eq. (27) at t_j = 50.5 + 0.5 j, on the grid (k step)
    EXPECT_EQ(Od(j), std::sin(0.1 * (static_cast<double>(5050 + 50 * j) * 0.01))) << "j = " << j;
}

}  // namespace
}  // namespace koopinv
