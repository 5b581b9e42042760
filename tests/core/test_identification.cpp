// SPDX-License-Identifier: GPL-3.0-or-later
// The operator's basis (koopman_operator.h), Eq. (29) (fitOperator), the experiments and their
// Monte Carlo averaging (identification.h), and noise-free identification of the paper's study
// against the analytic minimum-norm K.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification.h"
#include "core/random_stream.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using Complex = std::complex<double>;

/// A deterministic rows x cols matrix of U[-1, 1) entries (tests need fixed numbers, not a
/// global RNG).
Eigen::MatrixXd fixedMatrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  const std::uint64_t key = streamKey(seed, Phase::identification, 0, 0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i)
    M.data()[i] = uniformVariate(key, Channel::process, static_cast<std::uint64_t>(i));
  return M;
}

TEST(Operator, BasisRowsAreShiftsThenDerivatives) {
  const OperatorShape shape{3, 0.05, 2};
  const double step = 0.01;
  const Eigen::Index s = 5, K = 120;
  for (const Reference& ref :
       {Reference::sine(1.0, 0.1, 0.0), Reference::multisine({{1.0, 0.7, 0.2}, {0.5, 3.0, -1.0}})}) {
    const Eigen::MatrixXd basis = basisOnGrid(ref, shape, step, s, K);
    ASSERT_EQ(basis.rows(), 2 * 3 + 2);
    ASSERT_EQ(basis.cols(), K + 1);
    for (Eigen::Index k = 0; k <= K; ++k) {
      // Row i < 2N: y_d(t_k - d dt) with d = i - N + 1 = -2, ..., 3 (row 0: the largest advance).
      for (int i = 0; i < 2 * shape.N; ++i) {
        const int d = shape.shiftOf(i);
        EXPECT_EQ(d, i - 2);
        // Bit for bit: both evaluate y_d at the grid time (k - d s) step.
        ASSERT_EQ(basis(i, k), referenceValue(ref, static_cast<double>(k - d * s) * step, 0))
            << "row " << i << ", k " << k;
      }
      // Rows 2N, 2N + 1: the first and second derivative at t_k.
      ASSERT_EQ(basis(6, k), referenceValue(ref, static_cast<double>(k) * step, 1)) << "k " << k;
      ASSERT_EQ(basis(7, k), referenceValue(ref, static_cast<double>(k) * step, 2)) << "k " << k;
    }
  }
  EXPECT_THROW(basisOnGrid(Reference::sine(1, 1, 0), shape, step, 0, K), std::invalid_argument);
  EXPECT_THROW(basisOnGrid(Reference::sine(1, 1, 0), OperatorShape{0, 0.05, 2}, step, s, K),
               std::invalid_argument);
}

TEST(Operator, InputIsInnerProductWithBasis) {
  const Eigen::MatrixXd basis = fixedMatrix(5, 30, 11);
  const Eigen::VectorXd K = fixedMatrix(5, 1, 12);
  const Eigen::RowVectorXd u = operatorInput(K, basis);
  ASSERT_EQ(u.size(), 30);
  for (Eigen::Index k = 0; k < 30; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < 5; ++i) sum += K(i) * basis(i, k);
    EXPECT_NEAR(u(k), sum, 1e-15);  // summation order may differ: a few ulps of terms <= 1
  }
  EXPECT_THROW(operatorInput(Eigen::VectorXd::Ones(4), basis), std::invalid_argument);
}

TEST(Identification, FitRecoversGeneratingOperatorOnFullRankProblem) {
  const Eigen::MatrixXd O = fixedMatrix(6, 40, 21);
  Eigen::VectorXd K(6);
  K << 0.5, -1.25, 2.0, 0.0, 3.5, -0.75;
  const Eigen::RowVectorXd Od = K.transpose() * O;
  const OperatorFit fit = fitOperator(O, Od, 1e-8);
  EXPECT_EQ(fit.rank, 6);
  EXPECT_EQ(fit.threshold, 1e-8);
  ASSERT_EQ(fit.singularValues.size(), 6);
  for (Eigen::Index i = 1; i < 6; ++i) EXPECT_GE(fit.singularValues(i - 1), fit.singularValues(i));
  const double condition = fit.singularValues(0) / fit.singularValues(5);
  // Backward-stable SVD solve: error ~ condition * eps relative (condition ~ 3 here).
  EXPECT_LT((fit.K - K).norm(), 1e-13 * condition * K.norm());
  EXPECT_LT(fit.residual, 1e-13 * Od.norm());  // exactly solvable: round-off only
}

TEST(Identification, RankThresholdDropsSmallSingularValues) {
  // O = U diag(3, 1, 0.5, 1e-10) V^T with orthonormal U (4 x 4) and V (30 x 5): the fifth
  // column of V is orthogonal to the row space of O.
  const Eigen::MatrixXd U = fixedMatrix(4, 4, 31).householderQr().householderQ();
  const Eigen::MatrixXd V =
      Eigen::MatrixXd(fixedMatrix(30, 5, 32).householderQr().householderQ()).leftCols(5);
  const Eigen::Vector4d s(3.0, 1.0, 0.5, 1e-10);
  const Eigen::MatrixXd O = U * s.asDiagonal() * V.leftCols(4).transpose();
  // O_d = 2 v1 - v2 + 0.5 v4 + 0.3 v5.
  const Eigen::RowVectorXd Od =
      (2.0 * V.col(0) - V.col(1) + 0.5 * V.col(3) + 0.3 * V.col(4)).transpose();

  const OperatorFit kept3 = fitOperator(O, Od, 1e-8);  // 1e-10 < 1e-8 * 3: dropped
  EXPECT_EQ(kept3.rank, 3);
  // K = sum_(i <= 3) u_i (v_i . O_d) / s_i.
  const Eigen::Vector4d expected3 = U.col(0) * (2.0 / 3.0) + U.col(1) * (-1.0 / 1.0);
  // The SVD of a matrix with singular values 3..1e-10 recovers U, V to ~eps s1 / gap: 1e-12.
  EXPECT_LT((kept3.K - expected3).norm(), 1e-12);
  // Residual: the parts of O_d along v4 and v5, sqrt(0.25 + 0.09).
  EXPECT_NEAR(kept3.residual, std::sqrt(0.25 + 0.09), 1e-12);
  EXPECT_NEAR(kept3.singularValues(3), 1e-10, 1e-15);  // reported, though not used

  const OperatorFit kept4 = fitOperator(O, Od, 1e-12);  // 1e-10 > 1e-12 * 3: kept
  EXPECT_EQ(kept4.rank, 4);
  // Keeping the tiny singular value adds 0.5 / 1e-10 u4: K changes wildly (ERRATA) while the
  // residual drops only by the v4 part.
  EXPECT_GT(kept4.K.norm(), 1e9);
  EXPECT_NEAR(kept4.residual, 0.3, 1e-5);  // 1e-5: the SVD's error in u4 is amplified by 1/s4
}

TEST(Identification, FitRejectsBadArguments) {
  const Eigen::MatrixXd O = fixedMatrix(3, 10, 41);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(9), 1e-8), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), 0.0), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), 1.0), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), -1e-8), std::invalid_argument);
}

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
  EXPECT_EQ(result.fit.rank, 2);  // every shifted sine lies in span{sin, cos} (ERRATA)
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

TEST(Identification, RunCaseReplaysBitForBitAndDependsOnSeed) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.tracking.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.identification.repetitions = 2;
  const CaseResult a = runCase(spec, 3).front();
  const CaseResult b = runCase(spec, 3).front();
  const CaseResult c = runCase(spec, 4).front();
  EXPECT_EQ(a.experiments, 84);
  EXPECT_TRUE(testing::sameBits(a.fit.K, b.fit.K));
  EXPECT_TRUE(testing::sameBits(a.fit.singularValues, b.fit.singularValues));
  EXPECT_TRUE(testing::sameBits(a.tracking.y, b.tracking.y));
  EXPECT_TRUE(testing::sameBits(a.tracking.u, b.tracking.u));
  ASSERT_TRUE(a.tracking.metrics && b.tracking.metrics);
  EXPECT_EQ(a.tracking.metrics->maxAbsError, b.tracking.metrics->maxAbsError);
  // Another seed: other disturbances, so another K and another measured output.
  EXPECT_GT((a.fit.K - c.fit.K).norm(), 1e-6);
  EXPECT_GT((a.tracking.y - c.tracking.y).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Identification, RunCaseRejectsOffGridCases) {
  CaseSpec spec = testing::paperCase();
  spec.op.dt = 0.505;
  EXPECT_FALSE(gridProblems(spec).empty());
  EXPECT_THROW(runCase(spec, 1), std::invalid_argument);
  EXPECT_TRUE(gridProblems(testing::paperCase()).empty());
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

}  // namespace
}  // namespace koopinv
