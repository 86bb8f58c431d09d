// SPDX-License-Identifier: MIT
#pragma once
// Exact 1D elastic solution of a flyer plate on a target of the same material.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace shatter::analysis {

/// \brief Free-surface velocity of the target for a flyer of thickness w [m] hitting a target
/// of thickness wt >= w [m] of the same linear-elastic material at v [m/s], uniaxial strain.
///
/// The compression front reaches the free surface at T1 = wt/C_l; the pulse lasts 2w/C_l (the
/// round trip in the flyer). The bodies are separate (contact carries no tension): at
/// t = 2wt/C_l the release reflected from the free surface reaches the impact face, the target
/// leaves the resting flyer and the pulse rings in the free-free target with period 2wt/C_l.
/// So v_fs = v on [T1 + k 2wt/C_l, T1 + k 2wt/C_l + 2w/C_l), k = 0, 1, ..., and 0 elsewhere.
/// For wt = 2w: v until 4w/C_l, 0 until 6w/C_l, v again until 8w/C_l (Meyers 1994, Dynamic
/// Behavior of Materials, ch. 7; the same solution as ../shared/reference/plate_impact_l1.py).
struct ElasticPlateImpact {
  double v = 148.0;      ///< impact velocity [m/s]
  double w = 3.128e-3;   ///< flyer thickness [m]
  double wt = 6.256e-3;  ///< target thickness [m]
  double cl = 12195.0;   ///< longitudinal wave speed sqrt((K + 4G/3)/rho) [m/s]

  double arrival() const { return wt / cl; }
  double pulse_length() const { return 2.0 * w / cl; }
  double period() const { return 2.0 * wt / cl; }

  /// Exact free-surface velocity at time t [m/s].
  double velocity(double t) const {
    if (t < arrival()) return 0.0;
    const double k = std::floor((t - arrival()) / period());
    const double s = t - arrival() - k * period();
    return s < pulse_length() ? v : 0.0;
  }
  /// Times in [t0, t1] where the exact solution jumps.
  std::vector<double> jumps(double t0, double t1) const {
    std::vector<double> out;
    for (int k = 0;; ++k) {
      const double a = arrival() + k * period();
      if (a > t1) break;
      for (double s : {a, a + pulse_length()})
        if (s > t0 && s < t1) out.push_back(s);
    }
    return out;
  }
};

}  // namespace shatter::analysis
