// SPDX-License-Identifier: MIT
// A formulation must say what a lattice particle weighs: one without particle_mass is not a
// Formulation. Positive control: SHATTER_COMPILE_CONTROL adds it.
#include "shatter/formulation/concepts.hpp"

struct Massless {
  static constexpr const char* name = "massless";
  static constexpr bool has_source = false;
  static constexpr bool needs_correction = false;
  template <int Dim, class Real>
  static Real weight(const shatter::Vec<Dim, Real>&) {
    return Real(1);
  }
  template <int Dim, class Real>
  static shatter::Mat3<Real> velocity_gradient(const shatter::Mat<Dim, Real>& L,
                                               const shatter::Vec<Dim, Real>&,
                                               const shatter::Vec<Dim, Real>&) {
    return shatter::embed3<Dim>(L);
  }
#ifdef SHATTER_COMPILE_CONTROL
  template <class Real, int Dim>
  static Real particle_mass(Real rho0, Real s, const shatter::Vec<Dim, Real>&) {
    return rho0 * s * s;
  }
#endif
};
static_assert(shatter::formulation::Formulation<Massless, 2>);
