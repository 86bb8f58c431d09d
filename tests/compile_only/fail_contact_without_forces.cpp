// SPDX-License-Identifier: MIT
// An enabled contact policy must give the driver its forces and energy: one without energy()
// is not a Contact. Positive control: SHATTER_COMPILE_CONTROL adds energy() and it compiles.
#include "shatter/contact/concepts.hpp"

struct HalfContact {
  static constexpr bool enabled = true;
  static constexpr const char* name = "half";
  double skin = 0.5;
  template <int Dim, class Real>
  Real add_forces(shatter::Particles<Dim, Real>&, const shatter::neighbour::PairList&,
                  std::span<const Real>, Real) {
    return Real(1);
  }
#ifdef SHATTER_COMPILE_CONTROL
  template <int Dim, class Real>
  Real energy(const shatter::Particles<Dim, Real>&, const shatter::neighbour::PairList&,
              std::span<const Real>) const {
    return Real(0);
  }
#endif
};
static_assert(shatter::contact::Contact<HalfContact>);
