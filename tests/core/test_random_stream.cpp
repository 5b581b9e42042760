// SPDX-License-Identifier: GPL-3.0-or-later
// Reproducible addressed variates (random_stream.h).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/random_stream.h"

namespace koopinv {
namespace {

/// x such that x ^ (x >> shift) = y (0 < shift < 64): the bits are recovered from the top down.
std::uint64_t unxorshift(std::uint64_t y, int shift) {
  std::uint64_t x = y;
  for (int known = shift; known < 64; known += shift) x = y ^ (x >> shift);
  return x;
}

/// The inverse of an odd number modulo 2^64, by Newton's iteration x <- x (2 - a x): each step
/// doubles the number of correct low bits, from 3 (a a = 1 mod 8).
std::uint64_t oddInverse(std::uint64_t a) {
  std::uint64_t x = a;
  for (int i = 0; i < 6; ++i) x *= 2 - a * x;
  return x;
}

/// The inverse of SplitMix64's output function detail::mix, step by step backwards: the input
/// that gives the output `bits`.
std::uint64_t unmix(std::uint64_t bits) {
  std::uint64_t z = unxorshift(bits, 31);
  z *= oddInverse(0x94D049BB133111EBULL);
  z = unxorshift(z, 27);
  z *= oddInverse(0xBF58476D1CE4E5B9ULL);
  return unxorshift(z, 30);
}

/// The documented mapping of 64 random bits to [-1, 1), computed in integers:
/// 2 m 2^-53 - 1 = (2 m - 2^53) 2^-53 with m = bits >> 11, exact in double.
double documentedVariate(std::uint64_t bits) {
  const std::int64_t m = static_cast<std::int64_t>(bits >> 11);
  return std::ldexp(static_cast<double>(2 * m - (std::int64_t{1} << 53)), -53);
}

TEST(RandomStream, VariatesLieInHalfOpenUnitInterval) {
  const std::uint64_t key = streamKey(3, Phase::identification, 0, 7);
  for (std::uint64_t j = 0; j < 100000; ++j) {
    for (Channel c : {Channel::process, Channel::measurement}) {
      const double xi = uniformVariate(key, c, j);
      ASSERT_GE(xi, -1.0);
      ASSERT_LT(xi, 1.0);
    }
  }
  // The extremes, on uniformVariate itself: the key for which draw j of channel c hits a chosen
  // SplitMix64 output (n = 2 j + c + 1, input key + n kGamma, mix inverted). Top 53 bits all
  // zero give exactly -1; all one give 1 - 2^-52, the largest value of the mapping, below 1.
  const auto keyFor = [](std::uint64_t bits, Channel c, std::uint64_t j) {
    const std::uint64_t n = 2 * j + static_cast<std::uint64_t>(c) + 1;
    return unmix(bits) - n * detail::kGamma;
  };
  for (const std::uint64_t j : {0ULL, 1ULL, 12345ULL, 1ULL << 40}) {
    for (Channel c : {Channel::process, Channel::measurement}) {
      for (const std::uint64_t bits : {0ULL, 0x7ffULL, ~0ULL, ~0x7ffULL, 1ULL << 11}) {
        ASSERT_EQ(detail::mix(unmix(bits)), bits);  // the inversion itself
        EXPECT_EQ(uniformVariate(keyFor(bits, c, j), c, j), documentedVariate(bits)) << std::hex << bits << std::dec << ", draw " << j;
      }
      EXPECT_EQ(uniformVariate(keyFor(0, c, j), c, j), -1.0);
      EXPECT_EQ(uniformVariate(keyFor(0x7ff, c, j), c, j), -1.0);  // the low 11 bits are dropped
      EXPECT_EQ(uniformVariate(keyFor(1ULL << 11, c, j), c, j), -1.0 + 0x1.0p-52);  // one step up
      EXPECT_EQ(uniformVariate(keyFor(~0ULL, c, j), c, j), 1.0 - 0x1.0p-52);
      EXPECT_EQ(uniformVariate(keyFor(~0x7ffULL, c, j), c, j), 1.0 - 0x1.0p-52);
    }
  }

  // The documented mapping against an independent computation, for many (key, channel, draw):
  // xi = 2 (bits >> 11) 2^-53 - 1 with bits = mix(key + n kGamma), here in integers,
  // (2 m - 2^53) 2^-53, which is exact (|2 m - 2^53| <= 2^53). And the draws of one key, of
  // both channels, are distinct numbers (53-bit variates: any collision among these few
  // thousand means two (channel, draw) pairs share an output).
  std::vector<std::uint64_t> keys{0ULL, ~0ULL, detail::kGamma};
  for (std::uint64_t seed : {1ULL, 2ULL, 99ULL})
    for (std::uint64_t experiment : {0ULL, 1ULL, 41ULL}) keys.push_back(streamKey(seed, Phase::identification, 2, experiment));
  for (const std::uint64_t k : keys) {
    std::set<double> seen;
    std::size_t draws = 0;
    for (std::uint64_t j = 0; j < 1000; ++j) {
      for (Channel c : {Channel::process, Channel::measurement}) {
        const std::uint64_t n = 2 * j + static_cast<std::uint64_t>(c) + 1;
        const double xi = uniformVariate(k, c, j);
        ASSERT_EQ(xi, documentedVariate(detail::mix(k + n * detail::kGamma))) << "key " << k << ", draw " << j;
        seen.insert(xi);
        ++draws;
      }
    }
    EXPECT_EQ(seen.size(), draws) << "key " << k;
    EXPECT_NE(uniformVariate(k, Channel::process, 7), uniformVariate(k, Channel::measurement, 7));
    EXPECT_NE(uniformVariate(k, Channel::measurement, 7), uniformVariate(k, Channel::process, 8));
  }
}

TEST(RandomStream, MappingWithoutConversionIsTheFormulaBitForBit) {
  // uniformFromBits against the formula as a double computation, 2 (bits >> 11) 2^-53 - 1, by
  // bytes (so also the sign of the zero at bits >> 11 = 2^52): at the edges of both halves of
  // [-1, 1) and for a million SplitMix64 outputs.
  const auto formula = [](std::uint64_t bits) { return 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0; };
  const auto sameBytes = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<std::uint64_t> bits{0ULL, 0x7ffULL, 1ULL << 11, 1ULL << 63, (1ULL << 63) | 0x7ffULL, (1ULL << 63) - 1,
                                  (1ULL << 63) + (1ULL << 11), ~0ULL, ~0x7ffULL, 0x5555555555555555ULL};
  for (std::uint64_t i = 0; i < 1000000; ++i) bits.push_back(detail::mix(i * detail::kGamma));
  for (const std::uint64_t b : bits) ASSERT_TRUE(sameBytes(uniformFromBits(b), formula(b))) << std::hex << b;
  EXPECT_TRUE(sameBytes(uniformFromBits(1ULL << 63), 0.0));
}

/// V lanes of GCC's vector extension, as the step loop declares them (core/simulation.cpp).
template <int V>
struct Lanes {
  typedef double D __attribute__((vector_size(8 * V)));
  typedef std::uint64_t I __attribute__((vector_size(8 * V)));
};
template <>
struct Lanes<1> {
  using D = double;
  using I = std::uint64_t;
};

/// uniformVariateLanes on the V keys from `keys`: out[i] for i < V.
template <int V>
void variateLanes(const std::uint64_t* keys, std::uint64_t increment, double* out) {
  typename Lanes<V>::I key;
  std::memcpy(&key, keys, sizeof key);
  typename Lanes<V>::D xi;
  uniformVariateLanes(key, increment, xi);
  std::memcpy(out, &xi, sizeof xi);
}

TEST(RandomStream, VariatesOfManyStreamsAreThoseOfEach) {
  // uniformVariateLanes, as the step loop draws a block's variates, on 1, 2, 4 and 8 lanes: the
  // numbers of uniformVariate, key by key, on blocks starting at each of 37 streams, both channels.
  std::vector<std::uint64_t> keys;
  for (std::uint64_t e = 0; e < 40; ++e) keys.push_back(streamKey(5, Phase::identification, 1, e));
  for (const Channel c : {Channel::process, Channel::measurement}) {
    for (const std::uint64_t draw : {0ULL, 1ULL, 10000ULL, 1ULL << 50}) {
      const std::uint64_t increment = drawIncrement(c, draw);
      for (std::size_t first = 0; first < 37; ++first) {
        double out[8];
        const auto check = [&](int lanes) {
          for (int i = 0; i < lanes; ++i)
            ASSERT_EQ(out[i], uniformVariate(keys[first + i], c, draw)) << lanes << " lanes, stream " << first + i;
        };
        variateLanes<1>(keys.data() + first, increment, out);
        check(1);
        variateLanes<2>(keys.data() + first, increment, out);
        check(2);
        if (first + 4 <= keys.size()) {
          variateLanes<4>(keys.data() + first, increment, out);
          check(4);
        }
        if (first + 8 <= keys.size()) {
          variateLanes<8>(keys.data() + first, increment, out);
          check(8);
        }
      }
    }
  }
}

TEST(RandomStream, MeanAndVarianceOfUniform) {
  // U[-1, 1): mean 0, variance 1/3; the variance of xi^2 is 1/5 - 1/9 = 4/45.
  const int n = 100000;
  for (std::uint64_t seed : {1ULL, 2ULL, 12345ULL}) {
    const std::uint64_t key = streamKey(seed, Phase::tracking, 0, 0);
    double sum = 0.0, sumSquares = 0.0;
    for (int j = 0; j < n; ++j) {
      const double xi = uniformVariate(key, Channel::measurement, static_cast<std::uint64_t>(j));
      sum += xi;
      sumSquares += xi * xi;
    }
    const double mean = sum / n, meanSquare = sumSquares / n;
    // Five standard errors (a false alarm with probability ~6e-7 per check): the standard error
    // of the mean is sqrt(1/3 / n) = 1.8e-3, that of the mean square sqrt(4/45 / n) = 9.4e-4.
    EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(1.0 / 3.0 / n)) << "seed " << seed;
    EXPECT_NEAR(meanSquare - mean * mean, 1.0 / 3.0, 5.0 * std::sqrt(4.0 / 45.0 / n)) << "seed " << seed;
  }
}

TEST(RandomStream, SameArgumentsGiveSameValue) {
  const std::uint64_t a = streamKey(9, Phase::identification, 4, 41);
  const std::uint64_t b = streamKey(9, Phase::identification, 4, 41);
  EXPECT_EQ(a, b);
  for (std::uint64_t j : {0ULL, 1ULL, 999ULL, 1ULL << 40})
    EXPECT_EQ(uniformVariate(a, Channel::process, j), uniformVariate(b, Channel::process, j));
}

TEST(RandomStream, DifferentKeysChannelsAndDrawsDiffer) {
  // Every coordinate of the stream name changes the key.
  std::set<std::uint64_t> keys;
  for (std::uint64_t seed : {1ULL, 2ULL})
    for (Phase phase : {Phase::identification, Phase::tracking})
      for (std::uint64_t repetition : {0ULL, 1ULL, 9ULL})
        for (std::uint64_t experiment : {0ULL, 1ULL, 41ULL})
          keys.insert(streamKey(seed, phase, repetition, experiment));
  EXPECT_EQ(keys.size(), 2u * 2u * 3u * 3u);
  // Repetition and experiment are not interchangeable.
  EXPECT_NE(streamKey(1, Phase::identification, 2, 3), streamKey(1, Phase::identification, 3, 2));

  // Channels and draws of one key are distinct numbers (53-bit variates: a collision among a
  // few thousand would be a ~1e-10 event, so any collision means the addressing is wrong).
  const std::uint64_t key = streamKey(1, Phase::identification, 0, 0);
  std::set<double> values;
  for (std::uint64_t j = 0; j < 2000; ++j) {
    values.insert(uniformVariate(key, Channel::process, j));
    values.insert(uniformVariate(key, Channel::measurement, j));
  }
  EXPECT_EQ(values.size(), 4000u);
  EXPECT_NE(uniformVariate(key, Channel::process, 0),
            uniformVariate(streamKey(2, Phase::identification, 0, 0), Channel::process, 0));
}

TEST(RandomStream, AddressingFollowsSplitMix64Sequence) {
  // Draw j of channel c is SplitMix64 output 2 j + c + 1 of the key: the channels interleave.
  // With key 0 this is the published SplitMix64 sequence for seed 0 (its reference outputs
  // 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4, 0x06c45d188009454f).
  const auto toUniform = [](std::uint64_t bits) {
    return 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0;
  };
  EXPECT_EQ(uniformVariate(0, Channel::process, 0), toUniform(0xe220a8397b1dcdafULL));
  EXPECT_EQ(uniformVariate(0, Channel::measurement, 0), toUniform(0x6e789e6aa1b965f4ULL));
  EXPECT_EQ(uniformVariate(0, Channel::process, 1), toUniform(0x06c45d188009454fULL));
}

TEST(RandomStream, GoldenValues) {
  // Computed once from this implementation and pinned: they fix the documented SplitMix64
  // mapping and the key derivation, so any change of the stream (and hence of every stored
  // disturbed result) is caught. Exact equality: the mapping is integer arithmetic and one
  // exact scaling.
  EXPECT_EQ(streamKey(1, Phase::identification, 0, 0), 8040910147163918950ULL);
  EXPECT_EQ(streamKey(2, Phase::identification, 0, 0), 17280895016415733663ULL);
  EXPECT_EQ(streamKey(1, Phase::tracking, 0, 0), 0x0bd45e243d68048eULL);
  EXPECT_EQ(streamKey(7, Phase::identification, 3, 41), 0xaf17fdeb1ee8ab6aULL);
  const std::uint64_t key = streamKey(1, Phase::identification, 0, 0);
  EXPECT_EQ(uniformVariate(key, Channel::process, 0), -0.34407236239231143);
  EXPECT_EQ(uniformVariate(key, Channel::process, 1), 0.010056097041886813);
  EXPECT_EQ(uniformVariate(key, Channel::process, 1000), -0.68966455867425225);
  EXPECT_EQ(uniformVariate(key, Channel::measurement, 0), 0.31494488311589763);
  EXPECT_EQ(uniformVariate(key, Channel::measurement, 1000), -0.25073156755278014);
}

}  // namespace
}  // namespace koopinv
