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
///
/// The mapping is computed without converting an integer to a double (uniformFromBits), so the
/// step loop draws for a block of streams at once in vector registers (uniformVariateLanes); the
/// numbers are those of the formula above, bit for bit.

#include <cstdint>
#include <cstring>

namespace koopinv {

enum class Phase : std::uint64_t { identification = 1, tracking = 2 };

/// The variate channels of one stream.
enum class Channel : std::uint64_t { process = 0, measurement = 1 };  // w and h

namespace detail {
inline constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;  // SplitMix64's increment

/// SplitMix64's output function (Steele, Lea and Flood 2014), for a std::uint64_t or lane by
/// lane for a vector of them (GCC's vector extension).
/// In place, so that a vector is never passed by value (whose ABI depends on the instruction set).
template <class U>
[[gnu::always_inline]] constexpr void mixInPlace(U& z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z = z ^ (z >> 31);
}
[[gnu::always_inline]] constexpr std::uint64_t mix(std::uint64_t z) {
  mixInPlace(z);
  return z;
}
}  // namespace detail

/// The key of the stream (seed, phase, repetition, experiment).
std::uint64_t streamKey(std::uint64_t seed, Phase phase, std::uint64_t repetition,
                        std::uint64_t experiment);

/// xi = 2 (bits >> 11) 2^-53 - 1, in [-1, 1), from 64 random bits. With t = bits >> 11 =
/// s 2^52 + f (s the top bit of t, f its low 52 bits), xi = f 2^-52 - (1 - s). The double whose
/// exponent is that of 1 and whose fraction is f is 1 + f 2^-52, and 2 - s is 1 or 2, both
/// exact; their difference f 2^-52 - (1 - s) is a multiple of 2^-52 in [-1, 1) and so exact
/// too: the same number, bit for bit (+0 for t = 2^52, as the formula gives), with integer
/// masks and one subtraction instead of a conversion, which baseline x86-64 cannot vectorise.
/// D is double and U std::uint64_t, or vectors of as many lanes of each (GCC's vector
/// extension): the same operations lane by lane, the result in `out`.
template <class D, class U>
[[gnu::always_inline]] inline void uniformFromBitsOf(const U& bits, D& out) {
  static_assert(sizeof(D) == sizeof(U));
  const U t = bits >> 11;
  const U onePlusF = 0x3FF0000000000000ULL | (t & 0x000FFFFFFFFFFFFFULL);
  const U twoMinusS = 0x4000000000000000ULL - (t & 0x0010000000000000ULL);
  D a, b;
  std::memcpy(&a, &onePlusF, sizeof a);
  std::memcpy(&b, &twoMinusS, sizeof b);
  out = a - b;
}
[[gnu::always_inline]] inline double uniformFromBits(std::uint64_t bits) {
  double xi;
  uniformFromBitsOf(bits, xi);
  return xi;
}

/// What draw `draw` of `channel` adds to a stream's key before mixing: the same for every stream.
[[gnu::always_inline]] constexpr std::uint64_t drawIncrement(Channel channel, std::uint64_t draw) {
  return (2 * draw + static_cast<std::uint64_t>(channel) + 1) * detail::kGamma;
}

/// Draw `draw` of `channel` of the stream `key`, uniform on [-1, 1). Inline: it runs once per
/// experiment and step.
[[gnu::always_inline]] inline double uniformVariate(std::uint64_t key, Channel channel, std::uint64_t draw) {
  return uniformFromBits(detail::mix(key + drawIncrement(channel, draw)));
}

/// uniformVariate of the lanes of a vector of keys (GCC's vector extension, or a plain
/// std::uint64_t), for a loop that draws as it steps.
template <class D, class U>
[[gnu::always_inline]] inline void uniformVariateLanes(const U& keys, std::uint64_t increment, D& out) {
  U bits = keys + increment;
  detail::mixInPlace(bits);
  uniformFromBitsOf(bits, out);
}

}  // namespace koopinv
