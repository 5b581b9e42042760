// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/model_inverse.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/number_text.h"

namespace koopinv {
namespace {

/// Distance to the imaginary axis below which a zero counts as on it (checkAssumptions'
/// default, so the two agree on which plants are admissible).
constexpr double kAxisTolerance = 1e-9;

/// e^(-37) = 8.5e-17: the start error of a sweep decays below round-off relative to the
/// forcing's size after 37 time constants of its slowest mode.
constexpr double kTimeConstants = 37.0;

/// The longest extension of either sweep, in steps (see model_inverse.h).
constexpr Eigen::Index kMaxExtensionSteps = 2'000'000;

/// Grid points of the reference evaluated at once during a sweep (bounded memory).
constexpr Eigen::Index kChunk = 4096;

/// Everything both inverses share: the normal form x = P xi + Z eta of the header.
struct NormalForm {
  int r = 0;
  Eigen::Index m = 0;   ///< n - r, the dimension of the internal state eta
  Eigen::MatrixXd Z;    ///< n x m, orthonormal basis of ker L
  Eigen::MatrixXd Az;   ///< m x m, Z^T Abar Z
  Eigen::MatrixXd Fv;   ///< m x (r+1): v = Fv (y_d, ..., y_d^(r))
  Eigen::RowVectorXd Fu;  ///< 1 x (r+1): u = Fu (y_d, ..., y_d^(r)) + Ge eta
  Eigen::RowVectorXd Ge;  ///< 1 x m, -C A^r Z / k
  std::vector<std::complex<double>> zeros;  ///< eigenvalues of Az, sorted by real part
};

void checkGrid(const char* function, double step, Eigen::Index steps) {
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument(std::string(function) + ": step: expected a positive finite value, got " +
                                numberText(step));
  if (steps < 0)
    throw std::invalid_argument(std::string(function) + ": steps: expected >= 0, got " +
                                std::to_string(steps));
}

NormalForm normalForm(const char* function, const Plant& plant, int relativeDegree) {
  const Eigen::Index n = plant.order();
  if (n < 1 || plant.A.cols() != n || plant.B.size() != n || plant.C.size() != n)
    throw std::invalid_argument(std::string(function) +
                                ": plant: expected A n x n, B n x 1 and C 1 x n with n >= 1");
  // The relative degree and the zeros by the plant's own analysis (Markov parameters relative
  // to their scale), so this agrees with checkAssumptions.
  const PlantProperties properties = analysePlant(plant);
  if (relativeDegree != properties.relativeDegree)
    throw std::invalid_argument(std::string(function) + ": relativeDegree: expected " +
                                std::to_string(properties.relativeDegree) +
                                " (the relative degree computed from the plant), got " +
                                std::to_string(relativeDegree));
  const int r = relativeDegree;
  const double k = properties.highFrequencyGain;

  NormalForm f;
  f.r = r;
  f.m = n - r;
  f.zeros = properties.zeros;

  Eigen::MatrixXd L(r, n);
  Eigen::RowVectorXd CAr = plant.C;
  for (int i = 0; i < r; ++i) {
    L.row(i) = CAr;
    CAr = CAr * plant.A;
  }
  // CAr is now C A^r. One QR of L^T gives both ker L and range L^T: L^T Pi = Q R, the first r
  // columns Q1 of Q span range L^T, the others ker L. P = L^+ = Q1 (L Q1)^-1 (L Q1 is r x r
  // and invertible, as L has full row rank r).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(L.transpose());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Q1 = Q.leftCols(r);
  const Eigen::MatrixXd LQ1 = L * Q1;
  const Eigen::MatrixXd P = Q1 * LQ1.partialPivLu().solve(Eigen::MatrixXd::Identity(r, r));
  f.Z = Q.rightCols(f.m);

  const Eigen::MatrixXd Abar = plant.A - plant.B * (CAr / k);
  f.Az = f.Z.transpose() * Abar * f.Z;
  f.Fv.resize(f.m, r + 1);
  f.Fv.leftCols(r) = f.Z.transpose() * Abar * P;
  f.Fv.col(r) = f.Z.transpose() * plant.B / k;
  // u = (y_d^(r) - C A^r (P xi + Z eta)) / k
  f.Fu.resize(r + 1);
  f.Fu.head(r) = -(CAr * P) / k;
  f.Fu(r) = 1.0 / k;
  f.Ge = -(CAr * f.Z) / k;
  return f;
}

/// The step-invariant matrices of eta' = A eta + v(t) with v linear between grid points,
/// from one exponential of an augmented matrix (as discretise does for the plant):
///
///     exp( [A h  I h  0]     [Phi  Gz  Gr]
///          [0    0    I]  =  [ 0    I   I]
///          [0    0    0] )   [ 0    0   I]
///
///     eta_(k+1) = Phi eta_k + (Gz - Gr) v_k + Gr v_(k+1).
struct Propagator {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd now;
  Eigen::MatrixXd next;
};

Propagator propagator(const Eigen::MatrixXd& A, double h) {
  const Eigen::Index m = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * m, 3 * m);
  M.topLeftCorner(m, m) = A * h;
  M.block(0, m, m, m) = Eigen::MatrixXd::Identity(m, m) * h;
  M.block(m, 2 * m, m, m).setIdentity();
  const Eigen::MatrixXd E = M.exp();
  Propagator p;
  p.Phi = E.topLeftCorner(m, m);
  p.next = E.block(0, 2 * m, m, m);
  p.now = E.block(0, m, m, m) - p.next;
  return p;
}

/// Runs eta_(j+1) = Phi eta_j + nowF R_j + nextF R_(j+1) over the grid indices from `from` to
/// `to` (either direction; j+1 is the next index visited), R_j = (y_d, ..., y_d^(r)) at
/// j step, and adds out eta_j to u(j) for the visited j in 0..u.size()-1.
void sweep(const Reference& reference, double step, int r, Eigen::Index from, Eigen::Index to,
           const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& nowF, const Eigen::MatrixXd& nextF,
           const Eigen::VectorXd& start, const Eigen::RowVectorXd& out, Eigen::RowVectorXd& u) {
  const Eigen::Index direction = to >= from ? 1 : -1;
  const Eigen::Index last = u.size() - 1;
  Eigen::VectorXd eta = start;
  Eigen::VectorXd work(eta.size());
  Eigen::VectorXd previous(r + 1);
  bool first = true;
  Eigen::Index j = from;
  while (true) {
    const Eigen::Index chunkEnd =
        direction > 0 ? std::min(to, j + kChunk - 1) : std::max(to, j - kChunk + 1);
    const Eigen::Index lo = std::min(j, chunkEnd);
    const Eigen::MatrixXd R = referenceOnGrid(reference, step, lo, std::max(j, chunkEnd), r);
    for (;; j += direction) {
      const Eigen::Index c = j - lo;
      if (!first) {
        work.noalias() = Phi * eta;
        work.noalias() += nowF * previous;
        work.noalias() += nextF * R.col(c);
        eta.swap(work);
      }
      first = false;
      previous = R.col(c);
      if (j >= 0 && j <= last) u(j) += out.dot(eta);
      if (j == chunkEnd) break;
    }
    if (j == to) return;
    j += direction;
  }
}

/// sign(A) by Newton's iteration X <- (mu X + (mu X)^-1) / 2 with determinant scaling
/// (Higham, Functions of Matrices, Sec. 5.5). It converges for any A without eigenvalues on
/// the imaginary axis, defective or not. The iteration needs X^-1 itself, obtained from an LU
/// factorisation's solve.
Eigen::MatrixXd matrixSign(const char* function, const Eigen::MatrixXd& A) {
  const Eigen::Index m = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd X = A;
  bool scaling = true;
  bool finishing = false;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(X);
    double mu = 1.0;
    if (scaling) {
      // |det X|^(-1/m) from the LU factor's diagonal, in logarithms so it cannot overflow.
      const double logDet = lu.matrixLU().diagonal().cwiseAbs().array().log().sum();
      mu = std::exp(-logDet / static_cast<double>(m));
    }
    const Eigen::MatrixXd Xinv = lu.solve(I);
    const Eigen::MatrixXd Xn = 0.5 * (mu * X + Xinv / mu);
    const double change = (Xn - X).lpNorm<1>() / Xn.lpNorm<1>();
    X = Xn;
    if (!std::isfinite(change)) break;
    if (finishing) return X;
    // Quadratic convergence: one more step after a change of 1e-8 reaches round-off.
    if (change <= 1e-8) finishing = true;
    if (change <= 1e-2) scaling = false;
  }
  throw std::invalid_argument(std::string(function) +
                              ": the sign function of the zero dynamics did not converge (a zero "
                              "too close to the imaginary axis)");
}

/// Orthonormal basis (first `rank` columns of a rank-revealing QR) of the range of `M`.
Eigen::MatrixXd rangeBasis(const Eigen::MatrixXd& M, Eigen::Index rank) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(M.rows(), M.rows());
  return Q.leftCols(rank);
}

/// The extension, in whole steps, after which a mode decaying at `rate` has fallen by e^-37.
Eigen::Index extensionSteps(double rate, double step) {
  const double steps = std::ceil(kTimeConstants / (rate * step));
  if (!(steps < static_cast<double>(kMaxExtensionSteps))) return kMaxExtensionSteps;
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(steps));
}

/// u's part that does not depend on eta: Fu (y_d, ..., y_d^(r)) on 0..steps.
Eigen::RowVectorXd directInput(const NormalForm& f, const Reference& reference, double step,
                               Eigen::Index steps) {
  return f.Fu * referenceOnGrid(reference, step, 0, steps, f.r);
}

}  // namespace

Eigen::RowVectorXd stableInverseInput(const Plant& plant, int relativeDegree,
                                      const Reference& reference, double step,
                                      Eigen::Index steps) {
  const char* function = "stableInverseInput";
  checkGrid(function, step, steps);
  const NormalForm f = normalForm(function, plant, relativeDegree);
  Eigen::Index stableCount = 0;
  double stableRate = std::numeric_limits<double>::infinity();
  double unstableRate = std::numeric_limits<double>::infinity();
  for (const std::complex<double>& z : f.zeros) {
    if (std::abs(z.real()) <= kAxisTolerance)
      throw std::invalid_argument(std::string(function) +
                                  ": expected no zero on the imaginary axis, got a zero at " +
                                  complexText(z));
    if (z.real() < 0.0) {
      ++stableCount;
      stableRate = std::min(stableRate, -z.real());
    } else {
      unstableRate = std::min(unstableRate, z.real());
    }
  }
  Eigen::RowVectorXd u = directInput(f, reference, step, steps);
  const Eigen::Index m = f.m;
  if (m == 0) return u;  // r = n: no internal dynamics
  const Eigen::Index unstableCount = m - stableCount;

  // Invariant subspaces from the projectors (I -/+ sign(A_z)) / 2; their ranks (traces) must
  // match the count of zeros on each side.
  const Eigen::MatrixXd S = matrixSign(function, f.Az);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd stableProjector = 0.5 * (I - S);
  const Eigen::MatrixXd unstableProjector = 0.5 * (I + S);
  if (std::abs(stableProjector.trace() - static_cast<double>(stableCount)) > 0.25)
    throw std::invalid_argument(std::string(function) +
                                ": the stable and unstable zeros could not be separated (a zero "
                                "too close to the imaginary axis)");
  // Block-diagonal coordinates eta = T (eta_s; eta_u), T = [Q_s Q_u].
  Eigen::MatrixXd T(m, m);
  T.leftCols(stableCount) = rangeBasis(stableProjector, stableCount);
  T.rightCols(unstableCount) = rangeBasis(unstableProjector, unstableCount);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(T);
  const Eigen::MatrixXd blocks = lu.solve(f.Az * T);  // block diagonal up to round-off
  const Eigen::MatrixXd forcing = lu.solve(f.Fv);     // w = T^-1 v = (T^-1 Fv) R
  const Eigen::RowVectorXd out = f.Ge * T;

  if (stableCount > 0) {
    // Forward from the far past, starting at the equilibrium -A_s^-1 w_s of the forcing at
    // the start.
    const Eigen::Index s = stableCount;
    const Eigen::MatrixXd As = blocks.topLeftCorner(s, s);
    const Eigen::MatrixXd Ws = forcing.topRows(s);
    const Propagator p = propagator(As, step);
    const Eigen::Index from = -extensionSteps(stableRate, step);
    const Eigen::MatrixXd R0 = referenceOnGrid(reference, step, from, from, f.r);
    const Eigen::VectorXd start = -As.partialPivLu().solve(Ws * R0.col(0));
    sweep(reference, step, f.r, from, steps, p.Phi, p.now * Ws, p.next * Ws, start,
          out.head(s), u);
  }
  if (unstableCount > 0) {
    // Backward from the far future: in reversed time tau = -t, d eta_u / d tau = -A_u eta_u -
    // w_u is stable and has the same form, stepped from grid index j + 1 to j.
    const Eigen::Index s = unstableCount;
    const Eigen::MatrixXd Au = blocks.bottomRightCorner(s, s);
    const Eigen::MatrixXd Wu = forcing.bottomRows(s);
    const Eigen::MatrixXd minusAu = -Au;
    const Propagator p = propagator(minusAu, step);
    const Eigen::Index from = steps + extensionSteps(unstableRate, step);
    const Eigen::MatrixXd R0 = referenceOnGrid(reference, step, from, from, f.r);
    const Eigen::VectorXd start = -Au.partialPivLu().solve(Wu * R0.col(0));
    const Eigen::MatrixXd nowF = -(p.now * Wu);
    const Eigen::MatrixXd nextF = -(p.next * Wu);
    sweep(reference, step, f.r, from, 0, p.Phi, nowF, nextF, start, out.tail(s), u);
  }
  return u;
}

Eigen::RowVectorXd causalInverseInput(const Plant& plant, int relativeDegree,
                                      const Reference& reference, double step,
                                      Eigen::Index steps) {
  const char* function = "causalInverseInput";
  checkGrid(function, step, steps);
  const NormalForm f = normalForm(function, plant, relativeDegree);
  if (plant.x0.size() != plant.order())
    throw std::invalid_argument(std::string(function) + ": plant: expected x0 n x 1");
  Eigen::RowVectorXd u = directInput(f, reference, step, steps);
  if (f.m == 0) return u;
  const Propagator p = propagator(f.Az, step);
  const Eigen::VectorXd start = f.Z.transpose() * plant.x0;
  sweep(reference, step, f.r, 0, steps, p.Phi, p.now * f.Fv, p.next * f.Fv, start, f.Ge, u);
  return u;
}

}  // namespace koopinv
