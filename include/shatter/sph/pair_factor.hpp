// SPDX-License-Identifier: MIT
#pragma once
// Storage of pair factors f_ij in [0, 1] (pseudo-spring interaction factors) in 16 bits, one per
// pair-list entry: f = q / 65535, a resolution of 1.5e-5, far below any damage increment that
// matters, at half the bytes of a float (2 B per entry, ~16 B per particle in 2D).
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace shatter::sph {

struct PairFactor {
  using Stored = std::uint16_t;
  static constexpr Stored one = 65535;

  static float value(Stored q) { return float(q) * (1.0f / 65535.0f); }
  /// Nearest stored value; a factor above zero never rounds to zero (only a rule breaks a
  /// spring). value(pack(value(q))) == q for every q, so re-packing an unchanged factor is exact.
  static Stored pack(float f) {
    if (!(f > 0.0f)) return 0;
    if (f >= 1.0f) return one;
    const long q = std::lround(double(f) * 65535.0);
    return Stored(std::clamp<long>(q, 1, one));
  }
};

}  // namespace shatter::sph
