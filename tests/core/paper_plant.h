// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file paper_plant.h
/// The paper's plant and study settings (Section V.A, with G = (0 0 0 1)^T), shared by the
/// core tests so they are written once:
///
///     G(s) = (s - 1)(s + 2) / ((s + 0.5)(s + 1)(s^2 + 2 s + 2)),   r = 2
///
/// Reference sin(0.1 t), N = 20, dt = 0.5, step 0.01, samples 50.5 + 0.5 j (j < 100),
/// horizon 100, window [50.5, 100], rank threshold 1e-8, no disturbance.
///
/// Also the one comparison helper the core tests share (sameBits), so it is not written twice.

#include <complex>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/study.h"

namespace koopinv::testing {

inline Plant paperPlant() {
  Plant p;
  p.A.resize(4, 4);
  p.A << 0, 1, 0, 0,
         0, 0, 1, 0,
         0, 0, 0, 1,
         -1, -4, -5.5, -3.5;
  p.B = Eigen::Vector4d(0, 0, 0, 1);
  p.C = Eigen::RowVector4d(-2, 1, 1, 0);
  p.G = Eigen::Vector4d(0, 0, 0, 1);
  p.x0 = Eigen::Vector4d::Zero();
  return p;
}

/// The paper-nominal case (assets/studies/paper-nominal.json).
inline CaseSpec paperCase() {
  CaseSpec spec;
  spec.label = "paper";
  spec.plant = paperPlant();
  spec.relativeDegree = 2;
  spec.reference = Reference::sine(1.0, 0.1, 0.0);
  spec.op = OperatorSpec{20, 0.5};
  spec.simulation = SimulationSpec{0.01, Hold::foh, Hold::foh};
  spec.identification.samples = SampleSpec{50.5, 0.5, 100};
  spec.identification.repetitions = 1;
  spec.identification.rankThreshold = 1e-8;
  spec.tracking.horizon = 100.0;
  spec.tracking.divergenceBound = 1e6;
  spec.tracking.windowBegin = 50.5;
  spec.tracking.windowEnd = 100.0;
  return spec;
}

/// G(s) = C (sI - A)^-1 B at s, by a complex linear solve.
inline std::complex<double> transferFunction(const Plant& plant, std::complex<double> s) {
  const Eigen::Index n = plant.order();
  const Eigen::MatrixXcd M =
      s * Eigen::MatrixXcd::Identity(n, n) - plant.A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(plant.B.cast<std::complex<double>>());
  return (plant.C.cast<std::complex<double>>() * x)(0);
}

/// Bit-for-bit equality of two matrices, reporting the first differing entry (not the whole
/// matrix, which would drown the log).
inline ::testing::AssertionResult sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << " x " << a.cols()
                                         << " vs " << b.rows() << " x " << b.cols();
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!(a(i, j) == b(i, j)))
        return ::testing::AssertionFailure()
               << "entry (" << i << ", " << j << "): " << a(i, j) << " vs " << b(i, j);
  return ::testing::AssertionSuccess();
}

}  // namespace koopinv::testing
