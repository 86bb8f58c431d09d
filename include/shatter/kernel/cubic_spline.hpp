// SPDX-License-Identifier: MIT
#pragma once
#include <numbers>

namespace shatter::kernel {

/// \brief Cubic B-spline (Monaghan & Lattanzio 1985, A&A 149, 135), support 2h.
///
/// W = sigma_d {1 - 1.5 q^2 + 0.75 q^3 (q < 1); 0.25 (2 - q)^3 (1 <= q < 2)}, q = r/h,
/// sigma_1 = 2/(3h), sigma_2 = 10/(7 pi h^2), sigma_3 = 1/(pi h^3).
struct CubicSpline {
  static constexpr double support = 2.0;
  static constexpr const char* name = "cubic-spline";

  template <int Dim, class Real>
  static constexpr Real sigma(Real h) {
    static_assert(Dim >= 1 && Dim <= 3, "CubicSpline: Dim must be 1, 2 or 3");
    constexpr Real pi = std::numbers::pi_v<Real>;
    if constexpr (Dim == 1)
      return Real(2) / (Real(3) * h);
    else if constexpr (Dim == 2)
      return Real(10) / (Real(7) * pi * h * h);
    else
      return Real(1) / (pi * h * h * h);
  }
  template <int Dim, class Real>
  static constexpr Real W(Real r, Real h) {
    const Real q = r / h;
    if (q >= Real(2)) return Real(0);
    if (q >= Real(1)) {
      const Real t = Real(2) - q;
      return sigma<Dim>(h) * Real(0.25) * t * t * t;
    }
    return sigma<Dim>(h) * (Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q);
  }
  template <int Dim, class Real>
  static constexpr Real dW(Real r, Real h) {
    const Real q = r / h;
    if (q >= Real(2)) return Real(0);
    if (q >= Real(1)) {
      const Real t = Real(2) - q;
      return -sigma<Dim>(h) / h * Real(0.75) * t * t;
    }
    return sigma<Dim>(h) / h * (Real(-3) * q + Real(2.25) * q * q);
  }
  /// \brief dW/dr / r [1/m^(Dim+2)], so that grad_i W_ij = dW_r(r, h) x_ij: the pair passes'
  /// form. On q < 1 the factor q of dW cancels against 1/r (finite at r = 0); one division by
  /// q remains on 1 <= q < 2.
  template <int Dim, class Real>
  static constexpr Real dW_r(Real r, Real h) {
    const Real ih = Real(1) / h;
    const Real q = r * ih;
    if (q >= Real(2)) return Real(0);
    const Real c = sigma<Dim>(h) * ih * ih;
    if (q >= Real(1)) {
      const Real t = Real(2) - q;
      return -c * Real(0.75) * t * t / q;
    }
    return c * (Real(-3) + Real(2.25) * q);
  }
};

}  // namespace shatter::kernel
