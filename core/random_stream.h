// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file random_stream.h
/// Reproducible random variates for the disturbances, independent of thread count and of the
/// order in which experiments are computed.
///
/// A stream is named by (seed, phase, repetition, experiment). Its variates are indexed by
/// (channel, draw): draw j of channel c is the SplitMix64 output number 2 j + c + 1 of the
/// stream's key, mapped to a uniform number by the top 53 bits:
///
///     xi = 2 (bits >> 11) 2^-53 - 1     in [-1, 1)
///
/// SplitMix64 is a fixed integer function, so the same key gives the same numbers with every
/// compiler and standard library (std:: distributions would not). Because draws are addressed,
/// not consumed, a variate that is not needed (the output noise between sample times) costs
/// nothing, and the stream of repetition m is the same whichever M a case asks for: the Monte
/// Carlo cases are nested.

#include <cstdint>

namespace koopinv {

enum class Phase : std::uint64_t { identification = 1, tracking = 2 };

/// The variate channels of one stream.
enum class Channel : std::uint64_t { process = 0, measurement = 1 };  // w and h

namespace detail {
inline constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;  // SplitMix64's increment

/// SplitMix64's output function (Steele, Lea and Flood 2014).
constexpr std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace detail

/// The key of the stream (seed, phase, repetition, experiment).
std::uint64_t streamKey(std::uint64_t seed, Phase phase, std::uint64_t repetition,
                        std::uint64_t experiment);

/// Draw `draw` of `channel` of the stream `key`, uniform on [-1, 1). Inline: it runs once per
/// experiment and step.
inline double uniformVariate(std::uint64_t key, Channel channel, std::uint64_t draw) {
  const std::uint64_t n = 2 * draw + static_cast<std::uint64_t>(channel) + 1;
  const std::uint64_t bits = detail::mix(key + n * detail::kGamma);
  return 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0;
}

}  // namespace koopinv
