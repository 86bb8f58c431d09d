// SPDX-License-Identifier: MIT
// A kernel without dW (the gradient every pair term needs) is not a Kernel: must not compile.
// Positive control: with SHATTER_COMPILE_CONTROL defined it has dW and the file compiles.
#include "shatter/kernel/concepts.hpp"

struct NoGradient {
  static constexpr double support = 2.0;
  static constexpr const char* name = "no-gradient";
  template <int Dim, class Real>
  static constexpr Real W(Real r, Real h) {
    return r < 2 * h ? Real(1) : Real(0);
  }
#ifdef SHATTER_COMPILE_CONTROL
  template <int Dim, class Real>
  static constexpr Real dW(Real, Real) {
    return Real(0);
  }
#endif
};
static_assert(shatter::kernel::Kernel<NoGradient, 3>);
