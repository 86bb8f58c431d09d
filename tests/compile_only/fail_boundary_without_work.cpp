// SPDX-License-Identifier: MIT
// An enabled boundary must report the work it does (the energy budget needs it): one without
// work() is not a Boundary. Positive control: SHATTER_COMPILE_CONTROL adds work().
#include "shatter/boundary/concepts.hpp"

struct Silent {
  static constexpr bool enabled = true;
  static constexpr const char* name = "silent";
  template <int Dim, class Real>
  Real add_forces(shatter::Particles<Dim, Real>&, std::span<const Real>, Real) {
    return Real(1);
  }
  template <int Dim, class Real>
  double energy(const shatter::Particles<Dim, Real>&, std::span<const Real>) const {
    return 0;
  }
#ifdef SHATTER_COMPILE_CONTROL
  double work() const {
    return 0;
  }
#endif
};
static_assert(shatter::boundary::Boundary<Silent>);
