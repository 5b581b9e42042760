// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/simulation.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/random_stream.h"

namespace koopinv {

const char* holdName(Hold hold) {
  switch (hold) {
    case Hold::foh: return "foh";
    case Hold::zoh: return "zoh";
    case Hold::partition: return "partition";
  }
  return "unknown";
}

Eigen::Index wholeSteps(double span, double step) {
  if (!(step > 0.0) || !std::isfinite(span) || span < 0.0) return -1;
  const double q = span / step;
  const double n = std::round(q);
  if (std::abs(q - n) > 1e-9 * std::max(1.0, std::abs(q))) return -1;
  return static_cast<Eigen::Index>(n);
}

Discretisation discretise(const Plant& plant, double step, Hold hold) {
  if (!(step > 0.0)) throw std::invalid_argument("discretise: expected a positive step");
  const Eigen::Index n = plant.order();
  // The augmented matrix of the header: states x, u, v (the slope of u over the step), w.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 3, n + 3);
  M.topLeftCorner(n, n) = plant.A * step;
  M.block(0, n, n, 1) = plant.B * step;
  M.block(0, n + 2, n, 1) = plant.G * step;
  M(n, n + 1) = 1.0;
  const Eigen::MatrixXd E = M.exp();

  Discretisation d;
  d.hold = hold;
  d.step = step;
  d.Phi = E.topLeftCorner(n, n);
  const Eigen::VectorXd Gz = E.block(0, n, n, 1);      // int_0^h e^(A s) ds B
  const Eigen::VectorXd Gr = E.block(0, n + 1, n, 1);  // int_0^h e^(A (h-s)) (s/h) ds B
  const Eigen::VectorXd Gw = E.block(0, n + 2, n, 1);  // int_0^h e^(A s) ds G
  switch (hold) {
    case Hold::foh:
      d.inputNow = Gz - Gr;
      d.inputNext = Gr;
      d.disturbance = Gw;
      break;
    case Hold::zoh:
      d.inputNow = Gz;
      d.inputNext = Eigen::VectorXd::Zero(n);
      d.disturbance = Gw;
      break;
    case Hold::partition:  // Eq. (34) as a left Riemann sum: e^(A h) (x_k + h (B u_k + G w_k))
      d.inputNow = d.Phi * plant.B * step;
      d.inputNext = Eigen::VectorXd::Zero(n);
      d.disturbance = d.Phi * plant.G * step;
      break;
  }
  return d;
}

namespace {

/// One step of the batch, Xn = X Phi^T + u drive^T (+ w Gw^T), fused over blocks of
/// experiments so the accumulators stay in registers. Blocks of fixed width vectorise; the
/// arithmetic per experiment is the same in a full block and in the remainder.
void advance(const Eigen::MatrixXd& Phi, const Eigen::VectorXd& drive,
             const Eigen::VectorXd& disturbance, bool withW, const double* u, const double* w,
             const Eigen::MatrixXd& X, Eigen::MatrixXd& Xn) {
  constexpr Eigen::Index width = 8;
  const Eigen::Index m = X.rows();
  const Eigen::Index n = X.cols();
  const auto block = [&](Eigen::Index j0, auto count) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc[width];
      const double b = drive(i);
      for (Eigen::Index jj = 0; jj < count; ++jj) acc[jj] = b * u[j0 + jj];
      if (withW) {
        const double g = disturbance(i);
        for (Eigen::Index jj = 0; jj < count; ++jj) acc[jj] += g * w[j0 + jj];
      }
      for (Eigen::Index l = 0; l < n; ++l) {
        const double p = Phi(i, l);
        const double* x = X.col(l).data() + j0;
        for (Eigen::Index jj = 0; jj < count; ++jj) acc[jj] += p * x[jj];
      }
      double* out = Xn.col(i).data() + j0;
      for (Eigen::Index jj = 0; jj < count; ++jj) out[jj] = acc[jj];
    }
  };
  Eigen::Index j0 = 0;
  for (; j0 + width <= m; j0 += width) block(j0, std::integral_constant<Eigen::Index, width>{});
  if (j0 < m) block(j0, m - j0);
}

}  // namespace

BatchResult simulateBatch(const Plant& plant, const Discretisation& disc,
                          const BatchRequest& request) {
  if (request.inputs == nullptr) throw std::invalid_argument("simulateBatch: no inputs");
  const Eigen::MatrixXd& U = *request.inputs;
  const Eigen::Index n = plant.order();
  const Eigen::Index m = U.rows();
  const Eigen::Index last = request.steps;
  const Eigen::Index R = static_cast<Eigen::Index>(request.recordAt.size());
  if (last < 0 || U.cols() <= last || disc.Phi.rows() != n || plant.x0.size() != n)
    throw std::invalid_argument("simulateBatch: inconsistent sizes");
  for (Eigen::Index i = 0; i < R; ++i) {
    const Eigen::Index k = request.recordAt[static_cast<std::size_t>(i)];
    if (k < 0 || k > last || (i > 0 && k <= request.recordAt[static_cast<std::size_t>(i - 1)]))
      throw std::invalid_argument("simulateBatch: recorded grid indices must increase within the grid");
  }
  const Disturbance& dist = request.disturbance;
  const bool noisy = dist.active();
  Eigen::Index holdSteps = 1;
  if (noisy) {
    holdSteps = wholeSteps(dist.hold, disc.step);
    if (holdSteps < 1) throw std::invalid_argument("simulateBatch: hold must be a whole number of steps");
    if (static_cast<Eigen::Index>(request.streams.size()) != m)
      throw std::invalid_argument("simulateBatch: one stream per experiment is needed");
  }
  const double bound = request.divergenceBound;
  const bool checkDivergence = std::isfinite(bound);

  BatchResult result;
  result.measured.resize(m, R);
  result.clean.resize(m, R);

  // The loop runs on xi_k = x_k - Gr u_k (Gr = inputNext), which folds the first-order hold's
  // two input terms into one:
  //     xi_(k+1) = Phi xi_k + (Phi Gr + inputNow) u_k + Gw w_k,     C x_k = C xi_k + (C Gr) u_k
  const Eigen::VectorXd drive = disc.Phi * disc.inputNext + disc.inputNow;
  const double feedthrough = plant.C.dot(disc.inputNext);
  const Eigen::MatrixXd PhiRows = disc.Phi;  // read row by row below
  const bool withW = dist.w != 0.0;

  // Everything the loop touches is allocated here. The state of the batch is stored one
  // column per state component (m x n), so each update is a fused pass over the m
  // experiments. The order of every sum is fixed, so an experiment's numbers do not depend on
  // how many others share its batch.
  Eigen::MatrixXd X(m, n);
  for (Eigen::Index j = 0; j < m; ++j)
    X.row(j) = (plant.x0 - disc.inputNext * U(j, 0)).transpose();
  Eigen::MatrixXd Xn(m, n);
  Eigen::VectorXd y(m);
  Eigen::VectorXd xiW = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m);
  Eigen::Index next = 0;  // next recorded index

  for (Eigen::Index k = 0; k <= last; ++k) {
    const bool record = next < R && request.recordAt[static_cast<std::size_t>(next)] == k;
    if (record || checkDivergence) {
      y = feedthrough * U.col(k);
      for (Eigen::Index l = 0; l < n; ++l) y += plant.C(l) * X.col(l);
      const std::uint64_t draw = static_cast<std::uint64_t>(k / holdSteps);
      for (Eigen::Index j = 0; j < m; ++j) {
        double measured = y(j);
        if (dist.h != 0.0) {
          const double xi = uniformVariate(request.streams[static_cast<std::size_t>(j)],
                                           Channel::measurement, draw);
          measured += dist.h * std::abs(y(j)) * xi;
        }
        if (checkDivergence) {
          const double u = U(j, k);
          if (!std::isfinite(measured) || !std::isfinite(u) || std::abs(u) > bound ||
              std::abs(measured) > bound) {
            result.diverged = true;
            result.divergedAt = k;
            return result;
          }
        }
        if (record) {
          result.measured(j, next) = measured;
          result.clean(j, next) = y(j);
        }
      }
      if (record) ++next;
    }
    if (k == last) break;

    if (withW) {
      if (k % holdSteps == 0) {
        const std::uint64_t draw = static_cast<std::uint64_t>(k / holdSteps);
        for (Eigen::Index j = 0; j < m; ++j)
          xiW(j) = uniformVariate(request.streams[static_cast<std::size_t>(j)], Channel::process, draw);
      }
      w = dist.w * U.col(k).cwiseAbs().cwiseProduct(xiW);
    }
    advance(PhiRows, drive, disc.disturbance, withW, U.col(k).data(), w.data(), X, Xn);
    X.swap(Xn);
  }
  return result;
}

BatchResult simulateInput(const Plant& plant, const Discretisation& disc, const Eigen::Ref<const Eigen::RowVectorXd>& u,
                          const Disturbance& disturbance, std::uint64_t stream, double divergenceBound) {
  if (u.size() < 1) throw std::invalid_argument("simulateInput: expected an input of at least one sample");
  const Eigen::MatrixXd inputs = u;
  BatchRequest request;
  request.inputs = &inputs;
  request.steps = inputs.cols() - 1;
  request.recordAt.resize(static_cast<std::size_t>(inputs.cols()));
  for (Eigen::Index k = 0; k < inputs.cols(); ++k) request.recordAt[static_cast<std::size_t>(k)] = k;
  request.disturbance = disturbance;
  request.streams = {stream};
  request.divergenceBound = divergenceBound;
  return simulateBatch(plant, disc, request);
}

}  // namespace koopinv
