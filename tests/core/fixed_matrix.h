// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file fixed_matrix.h
/// Fixed test matrices for the core tests that need numbers without a structure of their own
/// (the basis of operatorInput, the O of Eq. (29)): the same numbers on every machine, drawn
/// from the product's own addressed streams (random_stream.h), not from a global RNG.

#include <cstdint>

#include <Eigen/Dense>

#include "core/random_stream.h"

namespace koopinv::testing {

/// A deterministic rows x cols matrix of U[-1, 1) entries (tests need fixed numbers, not a
/// global RNG).
inline Eigen::MatrixXd fixedMatrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  const std::uint64_t key = streamKey(seed, Phase::identification, 0, 0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i)
    M.data()[i] = uniformVariate(key, Channel::process, static_cast<std::uint64_t>(i));
  return M;
}

}  // namespace koopinv::testing
