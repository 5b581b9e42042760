// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/random_stream.h"

namespace koopinv {
using detail::kGamma;
using detail::mix;

std::uint64_t streamKey(std::uint64_t seed, Phase phase, std::uint64_t repetition,
                        std::uint64_t experiment) {
  std::uint64_t key = mix(seed + kGamma);
  key = mix(key ^ (static_cast<std::uint64_t>(phase) * kGamma));
  key = mix(key ^ ((repetition + 1) * kGamma));
  key = mix(key ^ ((experiment + 1) * kGamma));
  return key;
}

}  // namespace koopinv
