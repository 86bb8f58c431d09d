// SPDX-License-Identifier: MIT
#pragma once
#include "shatter/core/error.hpp"
#include "shatter/material/eos/concepts.hpp"
#include "shatter/material/objective_rate.hpp"
#include "shatter/material/point.hpp"
#include "shatter/material/strength/radial_return.hpp"

namespace shatter::material {

/// \brief Parameters of von Mises plasticity with linear isotropic hardening (SI units).
template <class Real = double>
struct VonMisesParams {
  Real G = 0;        ///< shear modulus [Pa]
  Real sigma_y = 0;  ///< initial yield stress [Pa]
  Real H = 0;        ///< plastic (hardening) modulus d sigma_y / d eps_p [Pa], >= 0
};

/// \brief Von Mises (J2) plasticity with linear hardening sigma_y = sigma_y0 + H eps_p, on the
/// Jaumann rate, pressure from the EOS. No damage.
///
/// Radial return with hardening: d eps_p = (sigma_eq* - sigma_y(eps_p)) / (3G + H) (Simo & Hughes
/// 1998, box 3.2), exact for linear hardening.
template <EquationOfState Eos>
class VonMises {
 public:
  using Real = typename Eos::Real;
  using Params = VonMisesParams<Real>;
  struct State {
    Real eps_p = 0;  ///< equivalent plastic strain [-]
  };
  static constexpr bool has_damage = false;

  VonMises(Eos eos, Params prm) : eos_(eos), prm_(prm) {
    require_positive("VonMises", "shear modulus G", prm.G, "Pa");
    require_positive("VonMises", "yield stress sigma_y", prm.sigma_y, "Pa");
    require(prm.H >= 0, "VonMises", "hardening modulus H", prm.H, "[0, inf)", "Pa");
  }

  const char* name() const { return "von-mises"; }
  Real reference_density() const { return eos_.reference_density(); }
  Real shear_modulus() const { return prm_.G; }
  const Eos& eos() const { return eos_; }
  const Params& params() const { return prm_; }

  /// Yield stress sigma_y0 + H eps_p [Pa].
  Real yield_stress(Real eps_p) const { return prm_.sigma_y + prm_.H * eps_p; }
  /// Envelope for plots: pressure-independent [Pa].
  Real intact_strength(Real /*P*/) const { return prm_.sigma_y; }
  Real failed_strength(Real /*P*/) const { return prm_.sigma_y; }

  void update(Point<Real>& pt, State& s) const {
    const Real mu = pt.rho / eos_.reference_density() - Real(1);
    pt.p = eos_.pressure(mu, pt.e);
    pt.c = detail::longitudinal_speed(eos_.dp_drho(mu, pt.e), prm_.G, pt.rho,
                                      eos_.reference_density());
    pt.plastic_work = 0;
    if (!(pt.dt > 0)) return;
    Mat3<Real> S = trial_deviator(pt.S, pt.D, pt.W, prm_.G, pt.dt);
    const Real s_eq = von_mises(S);
    const Real sy = yield_stress(s.eps_p);
    if (s_eq > sy) {
      const Real dep = (s_eq - sy) / (Real(3) * prm_.G + prm_.H);
      s.eps_p += dep;
      const Real sy_new = yield_stress(s.eps_p);
      S *= sy_new / s_eq;
      pt.plastic_work = Real(0.5) * (sy + sy_new) * dep;
    }
    pt.S = S;
  }
  Real damage(const State& /*s*/) const { return 0; }
  Real plastic_strain(const State& s) const { return s.eps_p; }

 private:
  Eos eos_;
  Params prm_;
};

}  // namespace shatter::material
