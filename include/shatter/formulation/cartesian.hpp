// SPDX-License-Identifier: MIT
#pragma once
#include <cmath>

#include "shatter/core/types.hpp"
#include "shatter/formulation/concepts.hpp"

namespace shatter::formulation {

/// \brief Cartesian particles: uniaxial strain in 1D, plane strain in 2D, full 3D. A lattice
/// particle has mass rho0 s^Dim (per unit cross-section area in 1D, per unit depth in 2D, so
/// energies and forces are per m^2 and per m); the material sees L with zero out-of-plane rows
/// and columns (eps_zz = 0 in plane strain, eps_yy = eps_zz = 0 in uniaxial strain), and the
/// momentum equation has no source term.
struct Cartesian {
  static constexpr const char* name = "cartesian";
  static constexpr bool has_source = false;
  static constexpr bool needs_correction = false;

  /// The measure of a particle relative to the Cartesian one: 1 (contact and wall stiffnesses
  /// and the hourglass pair weights scale with it).
  template <int Dim, class Real>
  static constexpr Real weight(const Vec<Dim, Real>& /*x*/) {
    return Real(1);
  }

  template <class Real, int Dim>
  static Real particle_mass(Real rho0, Real spacing, const Vec<Dim, Real>& /*x*/) {
    return rho0 * std::pow(spacing, Real(Dim));
  }
  template <int Dim, class Real>
  static Mat3<Real> velocity_gradient(const Mat<Dim, Real>& L, const Vec<Dim, Real>& /*x*/,
                                      const Vec<Dim, Real>& /*v*/) {
    return embed3<Dim>(L);
  }
};

static_assert(Formulation<Cartesian, 1> && Formulation<Cartesian, 2> && Formulation<Cartesian, 3>);

}  // namespace shatter::formulation
