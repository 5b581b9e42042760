// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file koopman_operator.h
/// The Koopman-type operator, Definition 1 (Eq. (8)) and Eq. (9):
///
///     Phi(t) = ( y_d(t - d dt) for d = -N+1, ..., N ;  y_d^(i)(t) for i = 1, ..., r )
///     u(t)   = <K, Phi(t)>
///
/// | symbol | size       | meaning                                          |
/// |--------|------------|--------------------------------------------------|
/// | N      | scalar     | number of shifts each way (2N shifted copies)    |
/// | dt     | scalar     | shift between copies, a whole multiple of the step |
/// | r      | scalar     | relative degree                                  |
/// | Phi(t) | (2N+r) x 1 | the basis functions phi_i(t), advances first     |
/// | K      | (2N+r) x 1 | the operator's coefficients, same order          |
///
/// Entry i (0-based) of Phi: i < 2N is the shift d = i - N + 1 (i = 0 is the largest advance,
/// y_d(t + (N-1) dt)); i >= 2N is the derivative of order i - 2N + 1.
/// On the grid t_k = k h with dt = s h, the shifted copy is evaluated at (k - d s) h.

#include <vector>

#include <Eigen/Dense>

#include "core/reference.h"

namespace koopinv {

struct OperatorShape {
  int N = 0;
  double dt = 0.0;
  int r = 0;

  int size() const { return 2 * N + r; }
  /// The shift d of entry i (0-based), for i < 2N.
  int shiftOf(int i) const { return i - N + 1; }
};

/// The basis functions phi_i at the grid points t_k = k step, k = 0..last:
/// a (2N+r) x (last+1) matrix, one row per basis function. dt must be `dtSteps` steps.
Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index last);

/// The same on the grid points k = first..last (first may be negative: the preview before t = 0);
/// column k - first is t_k. The values at a grid point do not depend on first and last.
Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last);

/// Rows firstRow..firstRow+rowCount-1 of basisOnGrid(reference, shape, step, dtSteps, first, last),
/// the same numbers: a block of the per-basis experiments' inputs without the other rows.
Eigen::MatrixXd basisRowsOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                                Eigen::Index dtSteps, Eigen::Index firstRow, Eigen::Index rowCount,
                                Eigen::Index first, Eigen::Index last);

/// The basis functions of a sampled trajectory, at grid indices k = first..last (column k - first):
/// `samples` holds y_d (row 0) and its derivatives 1..r (rows 1..r) at the n grid points
/// k = 0..n-1 of a uniform grid on which dt is `dtSteps` steps; k may lie outside 0..n-1, where
/// y_d is held at its first (k < 0) and last (k >= n) sample and its derivatives are 0 (an input
/// that is constant outside its range). Entry i < 2N at k is y_d at k - d_i dtSteps, held the same
/// way.
Eigen::MatrixXd basisOnSamples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const OperatorShape& shape,
                               Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last);

/// Phi at the grid points steps[c] (column c, in any order) from `yd(k, order)`, y_d^(order) at
/// grid index k: entry i < 2N is yd(k - d_i dtSteps, 0), entry 2N + o - 1 is yd(k, o).
template <class YdAt>
Eigen::MatrixXd basisAt(const OperatorShape& shape, Eigen::Index dtSteps, const std::vector<Eigen::Index>& steps,
                        YdAt yd) {
  Eigen::MatrixXd basis(shape.size(), static_cast<Eigen::Index>(steps.size()));
  for (Eigen::Index c = 0; c < basis.cols(); ++c) {
    const Eigen::Index k = steps[static_cast<std::size_t>(c)];
    for (int i = 0; i < 2 * shape.N; ++i) basis(i, c) = yd(k - shape.shiftOf(i) * dtSteps, 0);
    for (int order = 1; order <= shape.r; ++order) basis(2 * shape.N + order - 1, c) = yd(k, order);
  }
  return basis;
}

/// Eq. (9) on the grid: u_k = <K, Phi(t_k)>, one value per column of `basis` (a row).
Eigen::RowVectorXd operatorInput(const Eigen::Ref<const Eigen::VectorXd>& K, const Eigen::Ref<const Eigen::MatrixXd>& basis);

/// y_d and its derivatives on a stretch of the grid: values(i, k - lo) is y_d^(i)(k step).
struct GridReference {
  Eigen::MatrixXd values;
  Eigen::Index lo = 0;
};

/// What operatorInputOnGrid reads of the reference: y_d and its derivatives 1..r on the grid
/// points k = -N dtSteps .. last + (N-1) dtSteps (referenceOnGrid). Row 0 on 0..last is the
/// y_d a tracking run is measured against, so a case evaluates its test reference once.
GridReference operatorReference(const Reference& reference, const OperatorShape& shape, double step,
                                Eigen::Index dtSteps, Eigen::Index last);

/// Eq. (9) on the grid k = 0..last without the whole basis: operatorInput(K, basisOnGrid(reference,
/// shape, step, dtSteps, last)) bit for bit, with Phi formed `chunkColumns` grid points at a time
/// (0: as many as fit in about 4 MB, at least 8). Each u_k is the same dot product of K with the
/// same column, whichever chunk holds it (Eigen's matrix-vector kernel reduces every column alone;
/// a chunk never holds a single column unless the grid does, which Eigen would reduce otherwise).
/// Memory: y_d and its derivatives on the shifted grid ((r + 1) (last + 2N dtSteps) values), one
/// chunk and u.
Eigen::RowVectorXd operatorInputOnGrid(const Eigen::Ref<const Eigen::VectorXd>& K, const Reference& reference,
                                       const OperatorShape& shape, double step, Eigen::Index dtSteps,
                                       Eigen::Index last, Eigen::Index chunkColumns = 0);

/// The same from `values` = operatorReference(reference, shape, step, dtSteps, last).
Eigen::RowVectorXd operatorInputOnGrid(const Eigen::Ref<const Eigen::VectorXd>& K, const GridReference& values,
                                       const OperatorShape& shape, Eigen::Index dtSteps, Eigen::Index last,
                                       Eigen::Index chunkColumns = 0);

/// The grid points per chunk operatorInputOnGrid uses for chunkColumns = 0: about 4 MB of Phi,
/// a multiple of 8, at least 8.
Eigen::Index operatorInputChunk(const OperatorShape& shape);

}  // namespace koopinv
