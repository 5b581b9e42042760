// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/koopman_operator.h"

#include <algorithm>
#include <stdexcept>

namespace koopinv {

Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index last) {
  return basisOnGrid(reference, shape, step, dtSteps, 0, last);
}

namespace {

void checkShape(const OperatorShape& shape, Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last) {
  if (shape.N < 1 || shape.r < 0 || dtSteps < 1 || last < first)
    throw std::invalid_argument("basisOnGrid: expected N >= 1, r >= 0, dt >= one step");
}

/// Rows firstRow.. of the basis at the grid points first..first + out.cols() - 1 into `out`, from
/// y_d and its derivatives at the grid points lo.. (`values`, row i the derivative of order i;
/// row 0 covers every shifted copy, rows 1.. the grid points of out). Filled column by column
/// (the matrix is column-major): entry i < 2N at t_k is y_d at k - d_i s.
void fillBasis(const GridReference& values, const OperatorShape& shape, Eigen::Index dtSteps, Eigen::Index firstRow,
               Eigen::Index first, Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index shifts = 2 * shape.N;
  const Eigen::Index rows = out.rows();
  const Eigen::Index shiftEnd = std::min(shifts, firstRow + rows);
  const Eigen::Index lo = values.lo;
  const Eigen::MatrixXd& v = values.values;
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    // Entry i at t_k is sample k - d_i s of y_d, i.e. for the advance-first order,
    // (k + (N-1) s - i s) - lo of row 0.
    const Eigen::Index newest = first + c + (shape.N - 1) * dtSteps - lo;
    double* column = out.col(c).data();
    for (Eigen::Index i = firstRow; i < shiftEnd; ++i) column[i - firstRow] = v(0, newest - i * dtSteps);
    for (Eigen::Index i = std::max(shifts, firstRow); i < firstRow + rows; ++i)
      column[i - firstRow] = v(i - shifts + 1, first + c - lo);
  }
}

}  // namespace

Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last) {
  return basisRowsOnGrid(reference, shape, step, dtSteps, 0, shape.size(), first, last);
}

Eigen::MatrixXd basisRowsOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                                Eigen::Index dtSteps, Eigen::Index firstRow, Eigen::Index rowCount,
                                Eigen::Index first, Eigen::Index last) {
  checkShape(shape, dtSteps, first, last);
  if (firstRow < 0 || rowCount < 1 || firstRow + rowCount > shape.size())
    throw std::invalid_argument("basisRowsOnGrid: the rows lie outside the basis");
  const Eigen::Index shifts = 2 * shape.N, endRow = firstRow + rowCount;
  // y_d on the grid points the block's shifted copies reach: row i is y_d at k - d_i s with
  // d_i = i - N + 1 increasing in i, so rows firstRow..endRow-1 reach first - d_(endRow-1) s ..
  // last - d_firstRow s; the derivative rows, first..last. One evaluation covers both, each
  // sine's sin and cos shared by every order: every value depends on its grid index alone.
  Eigen::Index lo = first, hi = last;
  if (firstRow < shifts) {
    const Eigen::Index lastShift = std::min(endRow, shifts) - 1;
    lo = first - shape.shiftOf(static_cast<int>(lastShift)) * dtSteps;
    hi = last - shape.shiftOf(static_cast<int>(firstRow)) * dtSteps;
  }
  const int maxOrder = endRow > shifts ? static_cast<int>(endRow - shifts) : 0;
  if (maxOrder > 0) {
    lo = std::min(lo, first);
    hi = std::max(hi, last);
  }
  const GridReference values{referenceOnGrid(reference, step, lo, hi, maxOrder), lo};
  Eigen::MatrixXd basis(rowCount, last - first + 1);
  fillBasis(values, shape, dtSteps, firstRow, first, basis);
  return basis;
}

Eigen::MatrixXd basisOnSamples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const OperatorShape& shape,
                               Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last) {
  if (shape.N < 1 || shape.r < 0 || dtSteps < 1 || last < first || samples.cols() < 1 || samples.rows() != shape.r + 1)
    throw std::invalid_argument("basisOnSamples: expected N >= 1, dt >= one step, y_d and its r derivatives at one sample or more");
  const Eigen::Index n = samples.cols();
  // y_d^(order) at grid index k, held beyond the samples (its derivatives are then zero).
  const auto held = [&](Eigen::Index k, int order) {
    if (k < 0) return order == 0 ? samples(0, 0) : 0.0;
    if (k >= n) return order == 0 ? samples(0, n - 1) : 0.0;
    return samples(order, k);
  };
  std::vector<Eigen::Index> steps(static_cast<std::size_t>(last - first + 1));
  for (Eigen::Index k = first; k <= last; ++k) steps[static_cast<std::size_t>(k - first)] = k;
  return basisAt(shape, dtSteps, steps, held);
}

Eigen::RowVectorXd operatorInput(const Eigen::Ref<const Eigen::VectorXd>& K, const Eigen::Ref<const Eigen::MatrixXd>& basis) {
  if (K.size() != basis.rows()) throw std::invalid_argument("operatorInput: K and Phi differ in size");
  return K.transpose() * basis;  // Eq. (9)
}

Eigen::Index operatorInputChunk(const OperatorShape& shape) {
  constexpr Eigen::Index bytes = Eigen::Index{4} << 20;
  const Eigen::Index columns = bytes / (static_cast<Eigen::Index>(sizeof(double)) * std::max(1, shape.size()));
  return std::max<Eigen::Index>(8, columns / 8 * 8);
}

GridReference operatorReference(const Reference& reference, const OperatorShape& shape, double step,
                                Eigen::Index dtSteps, Eigen::Index last) {
  checkShape(shape, dtSteps, 0, last);
  const Eigen::Index lo = -shape.N * dtSteps;
  return {referenceOnGrid(reference, step, lo, last + (shape.N - 1) * dtSteps, shape.r), lo};
}

Eigen::RowVectorXd operatorInputOnGrid(const Eigen::Ref<const Eigen::VectorXd>& K, const Reference& reference,
                                       const OperatorShape& shape, double step, Eigen::Index dtSteps,
                                       Eigen::Index last, Eigen::Index chunkColumns) {
  return operatorInputOnGrid(K, operatorReference(reference, shape, step, dtSteps, last), shape, dtSteps, last,
                             chunkColumns);
}

Eigen::RowVectorXd operatorInputOnGrid(const Eigen::Ref<const Eigen::VectorXd>& K, const GridReference& values,
                                       const OperatorShape& shape, Eigen::Index dtSteps, Eigen::Index last,
                                       Eigen::Index chunkColumns) {
  checkShape(shape, dtSteps, 0, last);
  if (K.size() != shape.size()) throw std::invalid_argument("operatorInput: K and Phi differ in size");
  if (values.lo != -shape.N * dtSteps || values.values.rows() != shape.r + 1 ||
      values.values.cols() != last + (2 * shape.N - 1) * dtSteps + 1)
    throw std::invalid_argument("operatorInputOnGrid: y_d is not on the grid the basis reaches (operatorReference)");
  const Eigen::Index chunk = chunkColumns > 0 ? std::max<Eigen::Index>(2, chunkColumns) : operatorInputChunk(shape);
  Eigen::MatrixXd basis(shape.size(), std::min(chunk + 1, last + 1));
  Eigen::RowVectorXd u(last + 1);
  for (Eigen::Index first = 0; first <= last;) {
    Eigen::Index columns = std::min(chunk, last + 1 - first);
    // A single column would be reduced by Eigen as a dot product, in another order than the
    // matrix-vector kernel: it joins the chunk before it.
    if (last + 1 - first - columns == 1) ++columns;
    fillBasis(values, shape, dtSteps, 0, first, basis.leftCols(columns));
    u.segment(first, columns) = operatorInput(K, basis.leftCols(columns));  // Eq. (9)
    first += columns;
  }
  return u;
}

}  // namespace koopinv
