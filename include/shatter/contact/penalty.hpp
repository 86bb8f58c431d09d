// SPDX-License-Identifier: MIT
#pragma once
// Penalty contact between particles that share no SPH interaction: particles of different
// bodies (and, with pseudo-springs, particles whose spring has broken). The candidate pairs come
// from contact/candidates.hpp; here is only the pair force.
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "shatter/contact/concepts.hpp"
#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace shatter::contact {

/// \brief Frictionless penalty contact that only pushes.
///
/// Each particle is a disc/sphere of diameter equal to its body's lattice spacing s. Two
/// particles closer than d0 = (s_i + s_j)/2 repel with F = k (d0 - r) along x_ij, and exert no
/// force otherwise, so contact carries compression and no tension and bodies separate freely.
/// The stiffness k = kappa * M_ij * s_ij^(Dim-2) scales with the harmonic mean of the two
/// longitudinal moduli M = rho c^2 [Pa], so the contact layer is about as stiff as kappa lattice
/// spacings of the material: a stress sigma closes the gap by ~ sigma/(kappa M) of a spacing.
/// (F is a force per unit depth in 2D and per unit area in 1D, as the particle masses are.)
/// The force is antisymmetric (momentum exact) and conservative, with potential energy
/// k (d0 - r)^2 / 2 per pair; the stable time step of the pair spring is reported to the
/// driver. Default kappa = 1: the interface is one spacing of material thick in compliance,
/// the same scale as the kernel smoothing, and the spring's period stays above the CFL step.
struct PenaltyContact {
  static constexpr bool enabled = true;
  static constexpr const char* name = "penalty";
  double kappa = 1.0;
  /// Verlet skin of the candidate list, in spacings: candidates are searched within (1 + skin)
  /// spacings and the search is repeated once a particle has moved skin/2 spacings.
  double skin = 0.5;

  PenaltyContact() = default;
  explicit PenaltyContact(double k) : kappa(k) {
    require_positive("PenaltyContact", "stiffness factor kappa", k);
  }

  template <int Dim, class Real>
  Real stiffness(const Particles<Dim, Real>& ps, std::size_t i, std::size_t j, Real s) const {
    const Real Mi = ps.rho[i] * ps.c[i] * ps.c[i], Mj = ps.rho[j] * ps.c[j] * ps.c[j];
    const Real M = Real(2) * Mi * Mj / (Mi + Mj);
    return Real(kappa) * M * std::pow(s, Real(Dim - 2));
  }

  /// Adds contact accelerations to ps.a; returns the smallest sqrt(m_red / k) of the pairs in
  /// contact [s] (the time step limit is a fraction of it), or +inf when none touches.
  template <int Dim, class Real>
  Real add_forces(Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
                  std::span<const Real> body_spacing) const {
    const std::size_t n = ps.size();
    return parallel_min<Real>(0, n, std::numeric_limits<Real>::infinity(), [&](std::size_t i) {
      Real tmin = std::numeric_limits<Real>::infinity();
      Vec<Dim, Real> f = Vec<Dim, Real>::Zero();
      for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
        const std::uint32_t j = pairs.index[k];
        const Real s = Real(0.5) * (body_spacing[ps.body[i]] + body_spacing[ps.body[j]]);
        const Vec<Dim, Real> xij = ps.x[i] - ps.x[j];
        const Real r = xij.norm();
        if (r >= s || r <= Real(0)) continue;
        const Real kij = stiffness(ps, i, j, s);
        f.noalias() += (kij * (s - r) / r) * xij;
        const Real mred = ps.m[i] * ps.m[j] / (ps.m[i] + ps.m[j]);
        tmin = std::min(tmin, std::sqrt(mred / kij));
      }
      ps.a[i] += f / ps.m[i];
      return tmin;
    });
  }

  /// Elastic energy stored in the contact springs [J] (per unit depth in 2D, area in 1D).
  template <int Dim, class Real>
  Real energy(const Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
              std::span<const Real> body_spacing) const {
    Real u = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
        const std::uint32_t j = pairs.index[k];
        if (j < i) continue;
        const Real s = Real(0.5) * (body_spacing[ps.body[i]] + body_spacing[ps.body[j]]);
        const Real r = (ps.x[i] - ps.x[j]).norm();
        if (r < s) u += Real(0.5) * stiffness(ps, i, j, s) * (s - r) * (s - r);
      }
    return u;
  }
};

}  // namespace shatter::contact
