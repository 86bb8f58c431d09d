// SPDX-License-Identifier: MIT
#pragma once
// Penalty contact between particles that share no SPH interaction: particles of different
// bodies (and, with pseudo-springs, particles whose spring has broken). The candidate pairs come
// from contact/candidates.hpp; here is only the pair force.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "shatter/contact/concepts.hpp"
#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/formulation/cartesian.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace shatter::contact {

/// \brief Penalty contact that only pushes, with Coulomb friction.
///
/// Each particle is a disc/sphere of diameter equal to its body's lattice spacing s. Two
/// particles closer than d0 = (s_i + s_j)/2 repel with F_n = k (d0 - r) along x_ij, and exert no
/// force otherwise, so contact carries compression and no tension and bodies separate freely.
/// The stiffness k = kappa * M_ij * s_ij^(Dim-2) scales with the harmonic mean of the two
/// longitudinal moduli M = rho c^2 [Pa], so the contact layer is about as stiff as kappa lattice
/// spacings of the material: a stress sigma closes the gap by ~ sigma/(kappa M) of a spacing.
/// (F is a force per unit depth in 2D and per unit area in 1D, as the particle masses are; with
/// a formulation whose particles weigh F::weight(x) times a Cartesian one, e.g. per radian r in
/// r-z, k is multiplied by the pair's mean weight, so the contact pressure and the spring's
/// time scale sqrt(m/k) stay those of the Cartesian contact.)
/// The normal force is antisymmetric (momentum exact) and conservative, with potential energy
/// k (d0 - r)^2 / 2 per pair; the stable time step of the pair spring is reported to the
/// driver. Default kappa = 1: the interface is one spacing of material thick in compliance,
/// the same scale as the kernel smoothing, and the spring's period stays above the CFL step.
///
/// Friction (Coulomb, the regularised form of DEM codes without a tangential spring; Cundall &
/// Strack 1979): a pair in contact with relative tangential velocity v_t feels
/// F_t = -min(mu F_n, m_ij |v_t| / dt) v_t / |v_t|, m_ij the reduced mass (the cap keeps one step
/// from reversing v_t). F_t is antisymmetric, so momentum stays exact; the power it dissipates,
/// -F_t . v_ij, is put into the two particles' internal energy, half each, so total energy is
/// conserved and the heat is tallied (friction_heat()). The coefficient mu is `friction` for
/// every pair of bodies, and for fragments of one body (particles whose spring has separated),
/// unless set_friction() gave that pair of bodies its own. Default 0: frictionless.
template <class Formulation = formulation::Cartesian>
struct BasicPenaltyContact {
  using formulation_type = Formulation;
  static constexpr bool enabled = true;
  static constexpr const char* name = "penalty";
  double kappa = 1.0;
  /// Verlet skin of the candidate list, in spacings: candidates are searched within (1 + skin)
  /// spacings and the search is repeated once a particle has moved skin/2 spacings.
  double skin = 0.5;
  double friction = 0.0;  ///< Coulomb coefficient mu of every pair without its own [-]

  BasicPenaltyContact() = default;
  explicit BasicPenaltyContact(double k, double mu = 0.0) : kappa(k), friction(mu) {
    require_positive("PenaltyContact", "stiffness factor kappa", k);
    require(mu >= 0.0, "PenaltyContact", "friction coefficient", mu, "[0, inf)");
  }

  /// Coulomb coefficient between bodies a and b (a == b: between fragments of one body).
  void set_friction(std::size_t a, std::size_t b, double mu) {
    require(mu >= 0.0, "PenaltyContact", "friction coefficient", mu, "[0, inf)");
    const std::size_t n = std::max(a, b) + 1;
    if (n > bodies_) {
      std::vector<double> t(n * n, -1.0);
      for (std::size_t p = 0; p < bodies_; ++p)
        for (std::size_t q = 0; q < bodies_; ++q) t[p * n + q] = pair_mu_[p * bodies_ + q];
      pair_mu_.swap(t);
      bodies_ = n;
    }
    pair_mu_[a * bodies_ + b] = pair_mu_[b * bodies_ + a] = mu;
  }
  double friction_between(std::size_t a, std::size_t b) const {
    if (a < bodies_ && b < bodies_) {
      const double mu = pair_mu_[a * bodies_ + b];
      if (mu >= 0.0) return mu;
    }
    return friction;
  }
  /// Heat friction has put into the particles so far [J] (per unit depth in 2D, area in 1D).
  double friction_heat() const { return heat_; }

  template <int Dim, class Real>
  Real stiffness(const Particles<Dim, Real>& ps, std::size_t i, std::size_t j, Real s) const {
    const Real Mi = ps.rho[i] * ps.c[i] * ps.c[i], Mj = ps.rho[j] * ps.c[j] * ps.c[j];
    const Real M = Real(2) * Mi * Mj / (Mi + Mj);
    Real k = Real(kappa) * M * std::pow(s, Real(Dim - 2));
    if constexpr (!std::is_same_v<Formulation, formulation::Cartesian>)
      k *= Real(0.5) *
           (std::abs(Formulation::weight(ps.x[i])) + std::abs(Formulation::weight(ps.x[j])));
    return k;
  }

  /// Adds contact accelerations to ps.a and the friction heat of a step dt [s] to ps.e (none
  /// for dt = 0); returns the smallest sqrt(m_red / k) of the pairs in contact [s] (the time step
  /// limit is a fraction of it), or +inf when none touches.
  template <int Dim, class Real>
  Real add_forces(Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
                  std::span<const Real> body_spacing, Real dt = Real(0)) {
    const std::size_t n = ps.size();
    const bool rubs =
        dt > Real(0) && (friction > 0.0 || std::any_of(pair_mu_.begin(), pair_mu_.end(),
                                                       [](double m) { return m > 0; }));
    if (rubs) heating_.assign(n, Real(0));
    const Real t =
        parallel_min<Real>(0, n, std::numeric_limits<Real>::infinity(), [&](std::size_t i) {
          Real tmin = std::numeric_limits<Real>::infinity();
          Vec<Dim, Real> f = Vec<Dim, Real>::Zero();
          Real q = 0;
          for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
            const std::uint32_t j = pairs.index[k];
            const Real s = Real(0.5) * (body_spacing[ps.body[i]] + body_spacing[ps.body[j]]);
            const Vec<Dim, Real> xij = ps.x[i] - ps.x[j];
            const Real r = xij.norm();
            if (r >= s || r <= Real(0)) continue;
            const Real kij = stiffness(ps, i, j, s);
            const Real fn = kij * (s - r);
            f.noalias() += (fn / r) * xij;
            // |m|: the mirror ghosts of an r-z axis weigh -m (formulation/axisymmetric.hpp).
            const Real mi = std::abs(ps.m[i]), mj = std::abs(ps.m[j]);
            const Real mred = mi * mj / (mi + mj);
            tmin = std::min(tmin, std::sqrt(mred / kij));
            if (rubs) {
              const Real mu = Real(friction_between(ps.body[i], ps.body[j]));
              if (mu > Real(0)) {
                const Vec<Dim, Real> nij = xij / r, vij = ps.v[i] - ps.v[j];
                const Vec<Dim, Real> vt = vij - vij.dot(nij) * nij;
                const Real vtn = vt.norm();
                if (vtn > Real(0)) {
                  const Vec<Dim, Real> ft = -(std::min(mu * fn, mred * vtn / dt) / vtn) * vt;
                  f.noalias() += ft;
                  q -= Real(0.5) * ft.dot(vij);
                }
              }
            }
          }
          ps.a[i] += f / ps.m[i];
          if (rubs) {
            ps.e[i] += dt * q / ps.m[i];
            heating_[i] = q;
          }
          return tmin;
        });
    if (rubs) {
      double p = 0;  // serial sum: independent of the thread count
      for (std::size_t i = 0; i < n; ++i) p += double(heating_[i]);
      heat_ += p * double(dt);
    }
    return t;
  }

  /// Elastic energy stored in the contact springs [J] (per unit depth in 2D, area in 1D): half
  /// of k (d0 - r)^2 / 2 for every visit of a pair from a row, so a pair seen from both
  /// particles counts once, and one with a mirror ghost of a symmetry plane (which has no row)
  /// counts half, the modelled half's share of a pair that straddles the plane.
  template <int Dim, class Real>
  Real energy(const Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
              std::span<const Real> body_spacing) const {
    Real u = 0;
    for (std::size_t i = 0; i < pairs.particles(); ++i)
      for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
        const std::uint32_t j = pairs.index[k];
        const Real s = Real(0.5) * (body_spacing[ps.body[i]] + body_spacing[ps.body[j]]);
        const Real r = (ps.x[i] - ps.x[j]).norm();
        if (r < s) u += Real(0.25) * stiffness(ps, i, j, s) * (s - r) * (s - r);
      }
    return u;
  }

  /// The friction heat so far (checkpoints; the rest is set up by the scene).
  template <class Ar>
  void serialize(Ar& ar) {
    ar(heat_);
  }

 private:
  std::vector<double> pair_mu_;  // bodies_ x bodies_, -1: the default `friction`
  std::size_t bodies_ = 0;
  std::vector<double> heating_;  // scratch: each particle's friction heating rate [W]
  double heat_ = 0;
};

/// \brief Penalty contact of Cartesian particles (uniaxial strain, plane strain, 3D).
using PenaltyContact = BasicPenaltyContact<>;

}  // namespace shatter::contact
