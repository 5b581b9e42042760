// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Doubles as bytes: little-endian IEEE 754 float64, 8 bytes a value. Lossless for every double
/// (-0, NaN, infinities, denormals), whatever the machine's byte order. The one encoding of the
/// run database's blobs and the figures' sidecars.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace koopinv {

inline std::string float64Bytes(const Eigen::Ref<const Eigen::RowVectorXd>& values) {
  std::string bytes(static_cast<std::size_t>(values.size()) * 8, '\0');
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double value = values(i);
    std::uint64_t bits;
    std::memcpy(&bits, &value, 8);
    for (int b = 0; b < 8; ++b) bytes[static_cast<std::size_t>(i) * 8 + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return bytes;
}

/// The values of float64Bytes; throws std::invalid_argument when the length is not 8 a value.
inline Eigen::RowVectorXd fromFloat64Bytes(const char* data, std::size_t size) {
  if (size % 8 != 0) throw std::invalid_argument("float64 bytes: the length is not a multiple of 8");
  Eigen::RowVectorXd values(static_cast<Eigen::Index>(size / 8));
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b)
      bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(data[static_cast<std::size_t>(i) * 8 + b])) << (8 * b);
    std::memcpy(&values(i), &bits, 8);
  }
  return values;
}

}  // namespace koopinv
