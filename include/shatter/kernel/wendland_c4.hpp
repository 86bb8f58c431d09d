// SPDX-License-Identifier: MIT
#pragma once
#include <numbers>

namespace shatter::kernel {

/// \brief Wendland C4 kernel (Wendland 1995), support 2h. With s = r/(2h):
/// 2D/3D W = sigma (1 - s)^6 (35 s^2 + 18 s + 3), sigma_2 = 3/(4 pi h^2),
/// sigma_3 = 165/(256 pi h^3); 1D W = 3/(4h) (1 - s)^5 (8 s^2 + 5 s + 1).
/// Smoother than C2 and wider in effect: more accurate gradients, more work per neighbour.
struct WendlandC4 {
  static constexpr double support = 2.0;
  static constexpr const char* name = "wendland-c4";

  template <int Dim, class Real>
  static constexpr Real sigma(Real h) {
    static_assert(Dim >= 1 && Dim <= 3, "WendlandC4: Dim must be 1, 2 or 3");
    constexpr Real pi = std::numbers::pi_v<Real>;
    if constexpr (Dim == 1)
      return Real(3) / (Real(4) * h);
    else if constexpr (Dim == 2)
      return Real(3) / (Real(4) * pi * h * h);
    else
      return Real(165) / (Real(256) * pi * h * h * h);
  }
  template <int Dim, class Real>
  static constexpr Real W(Real r, Real h) {
    const Real s = r / (Real(2) * h);
    if (s >= Real(1)) return Real(0);
    const Real t = Real(1) - s;
    const Real t2 = t * t;
    if constexpr (Dim == 1) {
      return sigma<Dim>(h) * t2 * t2 * t * (Real(8) * s * s + Real(5) * s + Real(1));
    } else {
      return sigma<Dim>(h) * t2 * t2 * t2 * (Real(35) * s * s + Real(18) * s + Real(3));
    }
  }
  template <int Dim, class Real>
  static constexpr Real dW(Real r, Real h) {
    const Real s = r / (Real(2) * h);
    if (s >= Real(1)) return Real(0);
    const Real t = Real(1) - s;
    const Real t2 = t * t;
    Real d;  // d/ds of the profile
    if constexpr (Dim == 1) {
      // d/ds[(1-s)^5 (8s^2+5s+1)] = -(1-s)^4 * 14 s (4 s + 1)
      d = -t2 * t2 * Real(14) * s * (Real(4) * s + Real(1));
    } else {
      // d/ds[(1-s)^6 (35s^2+18s+3)] = -(1-s)^5 * 56 s (5 s + 1)
      d = -t2 * t2 * t * Real(56) * s * (Real(5) * s + Real(1));
    }
    return sigma<Dim>(h) * d / (Real(2) * h);
  }
  /// \brief dW/dr / r [1/m^(Dim+2)], so that grad_i W_ij = dW_r(r, h) x_ij: the pair passes'
  /// form. The factor s = r / (2h) of dW cancels against 1/r: finite at r = 0.
  template <int Dim, class Real>
  static constexpr Real dW_r(Real r, Real h) {
    const Real ih = Real(1) / h;
    const Real s = Real(0.5) * r * ih;
    if (s >= Real(1)) return Real(0);
    const Real t = Real(1) - s;
    const Real t2 = t * t;
    Real d;  // d/ds of the profile, over s
    if constexpr (Dim == 1)
      d = -t2 * t2 * Real(14) * (Real(4) * s + Real(1));
    else
      d = -t2 * t2 * t * Real(56) * (Real(5) * s + Real(1));
    return sigma<Dim>(h) * d * Real(0.25) * ih * ih;
  }
};

}  // namespace shatter::kernel
