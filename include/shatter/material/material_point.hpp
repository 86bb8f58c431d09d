// SPDX-License-Identifier: MIT
#pragma once
// Material-point driver: one point along a prescribed strain path, through the model's real
// `update` (the call the SPH solver makes), for unit tests, plots and parameter studies.
//
// The `strain` of every sample is a logarithmic (true) strain integrated from the rate of
// deformation, compression positive:
//   uniaxial-strain, uniaxial-stress: axial strain ln(L0/L) = -integral D_xx dt;
//   hydrostatic: volumetric strain ln(rho/rho0) = -integral tr(D) dt;
//   shear: simple-shear amount gamma = integral L_xy dt (no sign convention needed).
// Under uniaxial strain ln(L0/L) = ln(1 + mu); chapter eq. 7.11 measures the deviator with the
// engineering strain mu/(1 + mu) instead, so a hypoelastic HEL is slightly lower than eq. 7.11's.
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/material/point.hpp"
#include "shatter/material/strength/concepts.hpp"
#include "shatter/material/update_range.hpp"

namespace shatter::material {

/// \brief Prescribed strain paths.
enum class StrainPath { uniaxial_strain, uniaxial_stress, hydrostatic, shear };

/// \brief Parses "uniaxial-strain", "uniaxial-stress", "hydrostatic" or "shear".
inline StrainPath parse_strain_path(std::string_view s) {
  if (s == "uniaxial-strain") return StrainPath::uniaxial_strain;
  if (s == "uniaxial-stress") return StrainPath::uniaxial_stress;
  if (s == "hydrostatic") return StrainPath::hydrostatic;
  if (s == "shear") return StrainPath::shear;
  throw ParameterError("material point: unknown path '" + std::string(s) +
                       "'; valid paths: uniaxial-strain, uniaxial-stress, hydrostatic, shear");
}

/// \brief The path: load 0 -> strain_max (0 -> -strain_max with `tension`), then back to 0 with
/// `unload`; `steps` steps per leg at |d strain/dt| = strain_rate.
template <class Real = double>
struct PathOptions {
  StrainPath path = StrainPath::uniaxial_strain;
  Real strain_max = Real(0.01);  ///< peak |strain| [-], > 0
  bool unload = false;           ///< return to zero strain after loading
  bool tension = false;          ///< load in tension (negative strain) instead of compression
  Real strain_rate = 1;          ///< |d strain / dt| [1/s], > 0
  int steps = 1000;              ///< steps per leg, >= 1
  Real e0 = 0;                   ///< initial specific internal energy [J/kg]
};

/// \brief Rejects a bad path before any work, naming the option.
template <class Real>
void validate(const PathOptions<Real>& o) {
  require(o.strain_max > 0 && o.strain_max < 2, "material point", "--strain-max", o.strain_max,
          "(0, 2)");
  require_positive("material point", "--strain-rate", o.strain_rate, "1/s");
  require(o.steps >= 1 && o.steps <= 100000000, "material point", "--steps", o.steps, "[1, 1e8]");
}

/// \brief One row of the history (end of a step; row 0 is the initial state).
template <class Real = double>
struct Sample {
  Real strain = 0;                    ///< path strain (see the header comment) [-]
  Real pressure = 0;                  ///< p [Pa], compression positive
  Real von_mises = 0;                 ///< sigma_eq = sqrt(3/2 S:S) [Pa]
  Real stress_xx = 0;                 ///< S_xx - p [Pa], tension positive
  Real damage = 0;                    ///< [0, 1]
  Real plastic_strain = 0;            ///< equivalent plastic strain [-]
  Real bulking = 0;                   ///< bulking pressure [Pa]
  Real phase_fraction = 0;            ///< JHB phase-2 fraction [-]
  Real rho = 0, e = 0, dt = 0;        ///< density, energy and step the update saw
  Mat3<Real> L = Mat3<Real>::Zero();  ///< velocity gradient of the step [1/s]
  Mat3<Real> S = Mat3<Real>::Zero();  ///< deviatoric stress after the step [Pa]
};

namespace detail {
template <class M>
typename M::Real plastic_strain_of(const M& m, const typename M::State& s) {
  if constexpr (requires { m.plastic_strain(s); })
    return m.plastic_strain(s);
  else
    return 0;
}
template <class M>
typename M::Real bulking_of(const M& m, const typename M::State& s) {
  if constexpr (requires { m.bulking_pressure(s); })
    return m.bulking_pressure(s);
  else
    return 0;
}
template <class M>
typename M::Real phase_of(const M& m, const typename M::State& s) {
  if constexpr (requires { m.phase_fraction(s); })
    return m.phase_fraction(s);
  else
    return 0;
}
}  // namespace detail

/// \brief Drives `model` along `opt`; returns 1 + legs * steps samples. Kinematics per step of
/// length dt: `step_point` (update_range.hpp), the same per-particle step the SPH solver runs,
/// with the path's velocity gradient L. Uniaxial stress
/// iterates the lateral rate L_yy = L_zz each step until |sigma_yy| <= 1e-9 G. The point starts
/// from `state` (the model's State: e.g. a Johnson-Cook temperature above room; default: the
/// virgin state).
template <StrengthModel M>
std::vector<Sample<typename M::Real>> drive(const M& model,
                                            const PathOptions<typename M::Real>& opt,
                                            typename M::State state = {}) {
  using Real = typename M::Real;
  validate(opt);
  const Real G = model.shear_modulus();
  const Real dt = opt.strain_max / (opt.steps * opt.strain_rate);
  Point<Real> pt;
  pt.rho = model.reference_density();
  pt.e = opt.e0;
  model.update(pt, state);  // dt = 0: p and c only
  std::vector<Sample<Real>> out;
  Real strain = 0;
  auto record = [&](const Mat3<Real>& L, Real step_dt) {
    Sample<Real> r;
    r.strain = strain, r.pressure = pt.p, r.von_mises = von_mises(pt.S);
    r.stress_xx = pt.S(0, 0) - pt.p, r.damage = model.damage(state);
    r.plastic_strain = detail::plastic_strain_of(model, state);
    r.bulking = detail::bulking_of(model, state), r.phase_fraction = detail::phase_of(model, state);
    r.rho = pt.rho, r.e = pt.e, r.dt = step_dt, r.L = L, r.S = pt.S;
    out.push_back(r);
  };
  record(Mat3<Real>::Zero(), 0);
  // One trial step from (pt, st) under L; returns the updated point.
  auto advance = [&](const Point<Real>& from, typename M::State& st, const Mat3<Real>& L) {
    Point<Real> q = from;
    step_point(model, L, dt, q, st);  // the SPH solver's per-particle step
    return q;
  };
  auto lateral_stress = [&](Real rate, Real d) {
    typename M::State st = state;
    Mat3<Real> L = Mat3<Real>::Zero();
    L.diagonal() << -rate, d, d;
    const Point<Real> q = advance(pt, st, L);
    return q.S(1, 1) - q.p;
  };
  Real lateral = 0;  // last converged lateral rate, the next step's first guess
  auto solve_lateral = [&](Real rate) {
    const Real tol = Real(1e-9) * G;
    Real a = lateral, fa = lateral_stress(rate, a);
    if (std::abs(fa) <= tol) return a;
    // Bracket: sigma_yy increases with the lateral stretch rate.
    Real step = Real(0.25) * std::abs(rate) + std::abs(lateral) * Real(0.1);
    Real b = a + (fa < 0 ? step : -step), fb = lateral_stress(rate, b);
    for (int i = 0; i < 60 && fa * fb > 0; ++i) {
      a = b, fa = fb, step *= 2;
      b = a + (fa < 0 ? step : -step), fb = lateral_stress(rate, b);
    }
    if (fa * fb > 0) return b;          // flat response (e.g. failed material): any rate will do
    for (int it = 0; it < 200; ++it) {  // Illinois false position
      const Real c = b - fb * (b - a) / (fb - fa), fc = lateral_stress(rate, c);
      if (std::abs(fc) <= tol || std::abs(b - a) <= Real(1e-14) * std::abs(rate)) return c;
      if (fc * fb < 0)
        a = b, fa = fb;
      else
        fa *= Real(0.5);
      b = c, fb = fc;
    }
    return b;
  };
  const Real sgn = opt.tension ? Real(-1) : Real(1);
  const int legs = opt.unload ? 2 : 1;
  out.reserve(1 + legs * opt.steps);
  for (int leg = 0; leg < legs; ++leg) {
    const Real rate = (leg == 0 ? sgn : -sgn) * opt.strain_rate;  // d strain / dt
    for (int k = 0; k < opt.steps; ++k) {
      Mat3<Real> L = Mat3<Real>::Zero();
      switch (opt.path) {
        case StrainPath::uniaxial_strain:
          L(0, 0) = -rate;
          break;
        case StrainPath::hydrostatic:
          L.diagonal().setConstant(-rate / Real(3));
          break;
        case StrainPath::shear:
          L(0, 1) = rate;
          break;
        case StrainPath::uniaxial_stress:
          lateral = solve_lateral(rate);
          L.diagonal() << -rate, lateral, lateral;
          break;
      }
      pt = advance(pt, state, L);
      strain += rate * dt;
      record(L, dt);
    }
  }
  return out;
}

/// \brief A point of the strength envelopes (without rate factor) for plots.
template <class Real = double>
struct EnvelopePoint {
  Real pressure = 0, intact = 0, failed = 0;  ///< [Pa]
};

/// \brief Intact and failed strength at n + 1 pressures in [p_lo, p_hi] [Pa]; empty for models
/// without a strength envelope (elastic).
template <StrengthModel M>
std::vector<EnvelopePoint<typename M::Real>> envelopes(const M& model, typename M::Real p_lo,
                                                       typename M::Real p_hi, int n) {
  using Real = typename M::Real;
  std::vector<EnvelopePoint<Real>> out;
  if constexpr (requires {
                  model.intact_strength(p_lo);
                  model.failed_strength(p_lo);
                }) {
    for (int i = 0; i <= n; ++i) {
      const Real P = p_lo + (p_hi - p_lo) * Real(i) / Real(n);
      out.push_back({P, model.intact_strength(P), model.failed_strength(P)});
    }
  }
  return out;
}

}  // namespace shatter::material
