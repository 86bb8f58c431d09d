// SPDX-License-Identifier: MIT
#pragma once
// An independent 1D reference for uniaxial strain: the flyer-plate problem on a Lagrangian
// staggered grid, through the same material-point update the SPH solver runs. Includes core/
// and material/ only (never sph/, solver/ or bond/): the reference must share the constitutive
// step and nothing of the particle method it checks.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/material/material_point.hpp"
#include "shatter/material/point.hpp"
#include "shatter/material/strength/concepts.hpp"
#include "shatter/material/update_range.hpp"

namespace shatter::analysis {

/// \brief Geometry and numerics of the 1D flyer plate (SI). The flyer occupies [-w, 0], the
/// target [0, wt], both of one material; both outer faces are free, and the contact face
/// carries compression only (it opens freely in tension, so a rebounding flyer separates).
struct Lagrangian1dConfig {
  double velocity = 148.0;             ///< impact velocity of the flyer [m/s]
  double flyer_thickness = 3.128e-3;   ///< w [m] (chapter section 7.4)
  double target_thickness = 6.256e-3;  ///< wt [m]
  int target_zones = 1000;   ///< zones through the target; the flyer gets the nearest spacing
  double end_time = 3.5e-6;  ///< [s]
  double cfl = 0.5;          ///< dt = cfl min(dx / (c (1 + 2 c_linear) + 4 c_quad^2 |du|))
  double c_quad = 1.5;       ///< von Neumann-Richtmyer quadratic coefficient [-]
  double c_linear = 0.06;    ///< Landshoff linear coefficient [-]
  std::vector<double> gauge_depths;  ///< gauge depths below the target's free surface [m]

  void validate() const {
    const char* w = "lagrangian 1d";
    require_positive(w, "velocity", velocity, "m/s");
    require_positive(w, "flyer thickness", flyer_thickness, "m");
    require(target_thickness >= flyer_thickness, w, "target thickness", target_thickness,
            "[flyer thickness, inf)", "m");
    require(target_zones >= 4 && target_zones <= 10000000, w, "target zones", target_zones,
            "[4, 1e7]");
    require_positive(w, "end time", end_time, "s");
    require(cfl > 0 && cfl <= 0.9, w, "cfl", cfl, "(0, 0.9]");
    require(c_quad >= 0 && c_quad <= 10, w, "quadratic viscosity c_quad", c_quad, "[0, 10]");
    require(c_linear >= 0 && c_linear <= 10, w, "linear viscosity c_linear", c_linear, "[0, 10]");
    for (double d : gauge_depths) require_in(w, "gauge depth", d, 0.0, target_thickness, "m");
  }
};

/// \brief Histories of one target zone (the zone holding the gauge depth) at the result's
/// gauge_time (full steps); `velocity` is the mean of its two nodes half a step earlier.
struct Lagrangian1dGauge {
  double depth = 0;  ///< reference depth of the zone centre below the free surface [m]
  std::vector<double> sigma_xx, damage, plastic_strain;  ///< [Pa] tension positive, [-], [-]
  std::vector<double> velocity;                          ///< [m/s]
};

/// \brief What one run gives back. Zones are the target's, ordered from the impact face to the
/// free surface; depths are reference (Lagrangian) distances of the zone centres below the
/// target's free surface, so an opened spall gap does not stretch a band's width.
struct Lagrangian1dResult {
  std::vector<double> time, velocity;  ///< free-surface velocity at half steps [s], [m/s]
  std::vector<double> gauge_time;      ///< times of the gauge samples [s]
  std::vector<Lagrangian1dGauge> gauges;
  std::vector<double> depth;                         ///< zone centres below the free surface [m]
  std::vector<double> damage;                        ///< at the end [-]
  std::vector<double> plastic_strain;                ///< at the end [-]
  std::vector<double> peak_tension;                  ///< largest sigma_xx over the run [Pa]
  double zone_thickness = 0;                         ///< target zone thickness [m]
  double flyer_thickness = 0, target_thickness = 0;  ///< as laid [m]
  std::size_t steps = 0;
  double momentum0 = 0, momentum = 0;  ///< total x-momentum per unit area [kg/(m s)]
  double energy0 = 0, energy = 0;      ///< kinetic + internal per unit area [J/m^2]
};

/// \brief Runs the flyer plate of `cfg` in `model` on a Lagrangian staggered grid: velocities on
/// nodes, stress, density, energy and model state on zones.
///
/// The scheme of von Neumann & Richtmyer (1950, J. Appl. Phys. 21, 232) with the elastic-plastic
/// zone update of Wilkins (1964, "Calculation of elastic-plastic flow", Methods in
/// Computational Physics 3, 211): leapfrog in time, node acceleration M_n a_n = (sigma - q)_right
/// - (sigma - q)_left per unit area (sigma tension positive, 0 outside a free face), and the
/// viscous pressure q = rho (c_quad^2 du^2 + c_linear c |du|) on a compressing zone (du < 0, du
/// the velocity jump across it; the linear term is Landshoff's, 1955). Each zone calls
/// material::step_point, the SPH solver's per-particle update, with L = diag(L_xx, 0, 0); L_xx =
/// ln(dx_new / dx_old) / dt is the rate whose continuity update exp(-L_xx dt) reproduces the
/// zone's exact density m / dx. The viscous work -q L_xx dt / rho heats the zone.
///
/// Contact: the flyer's rear node and the target's front node move freely; when the next
/// drift would make them cross, both take their common, momentum-conserving velocity. In
/// compression this is one node; in tension their free accelerations part them.
template <material::StrengthModel M>
Lagrangian1dResult run_lagrangian_1d(const M& model, const Lagrangian1dConfig& cfg) {
  using Real = typename M::Real;
  cfg.validate();
  const double wt = cfg.target_thickness;
  const int nt = cfg.target_zones;
  const int nf = std::max(1, int(std::lround(nt * cfg.flyer_thickness / wt)));
  const int nz = nf + nt, nn = nz + 2;  // zones; nodes (nf + 1 flyer, nt + 1 target)
  const double rho0 = double(model.reference_density());
  std::vector<double> x(nn), u(nn, 0.0), mass(nz), node_mass(nn, 0.0), q(nz, 0.0);
  // Node k of zone j: j < nf: nodes j, j + 1; target zone j >= nf: nodes j + 1, j + 2.
  auto left = [&](int j) { return j < nf ? j : j + 1; };
  for (int k = 0; k <= nf; ++k) x[k] = -cfg.flyer_thickness + cfg.flyer_thickness * k / nf;
  for (int k = 0; k <= nt; ++k) x[nf + 1 + k] = wt * k / nt;
  for (int k = 0; k <= nf; ++k) u[k] = cfg.velocity;
  std::vector<material::Point<Real>> pt(nz);
  std::vector<typename M::State> st(nz);
  for (int j = 0; j < nz; ++j) {
    mass[j] = rho0 * (x[left(j) + 1] - x[left(j)]);
    node_mass[left(j)] += 0.5 * mass[j];
    node_mass[left(j) + 1] += 0.5 * mass[j];
    pt[j].rho = Real(rho0);
    model.update(pt[j], st[j]);  // dt = 0: p and c only
  }
  Lagrangian1dResult r;
  r.zone_thickness = wt / nt, r.flyer_thickness = cfg.flyer_thickness, r.target_thickness = wt;
  r.peak_tension.assign(nt, -std::numeric_limits<double>::infinity());
  for (double d : cfg.gauge_depths) {
    Lagrangian1dGauge g;
    const int j = std::clamp(int((wt - d) / r.zone_thickness), 0, nt - 1);
    g.depth = wt - (j + 0.5) * r.zone_thickness;
    r.gauges.push_back(g);
  }
  auto sigma = [&](int j) { return double(pt[j].S(0, 0) - pt[j].p); };
  auto totals = [&](double& p, double& e) {
    p = e = 0;
    for (int k = 0; k < nn; ++k) p += node_mass[k] * u[k], e += 0.5 * node_mass[k] * u[k] * u[k];
    for (int j = 0; j < nz; ++j) e += mass[j] * double(pt[j].e);
  };
  totals(r.momentum0, r.energy0);
  auto time_step = [&] {
    double dt = std::numeric_limits<double>::infinity();
    for (int j = 0; j < nz; ++j) {
      const int a = left(j);
      const double du = std::abs(std::min(0.0, u[a + 1] - u[a])), c = double(pt[j].c);
      const double speed = c * (1 + 2 * cfg.c_linear) + 4 * cfg.c_quad * cfg.c_quad * du;
      dt = std::min(dt, (x[a + 1] - x[a]) / speed);
    }
    return cfg.cfl * dt;
  };
  std::vector<double> a(nn);
  const int fr = nf, tf = nf + 1, fs = nn - 1;  // flyer rear, target front, free surface
  double t = 0, dt_old = 0, dt = time_step();
  while (t < cfg.end_time) {
    // Kick: u^{n+1/2} = u^{n-1/2} + a^n (dt^{n-1/2} + dt^{n+1/2}) / 2 (u^0 at the first step).
    std::fill(a.begin(), a.end(), 0.0);
    for (int j = 0; j < nz; ++j) {
      const double s = sigma(j) - q[j];
      a[left(j)] += s, a[left(j) + 1] -= s;
    }
    const double kick = 0.5 * (dt_old + dt);
    for (int k = 0; k < nn; ++k) u[k] += kick * a[k] / node_mass[k];
    // Contact: the two face nodes would cross in this drift: one common velocity.
    if (x[tf] + dt * u[tf] < x[fr] + dt * u[fr]) {
      const double v =
          (node_mass[fr] * u[fr] + node_mass[tf] * u[tf]) / (node_mass[fr] + node_mass[tf]);
      u[fr] = u[tf] = v;
    }
    r.time.push_back(t + 0.5 * dt);
    r.velocity.push_back(u[fs]);
    // Drift, then the zones: viscosity at the half step and the material update.
    for (int k = 0; k < nn; ++k) x[k] += dt * u[k];
    for (int j = 0; j < nz; ++j) {
      const int k = left(j);
      const double dx_new = x[k + 1] - x[k], rho_new = mass[j] / dx_new;
      const double dx_old = mass[j] / double(pt[j].rho), du = u[k + 1] - u[k];
      const double rho_half = 0.5 * (double(pt[j].rho) + rho_new), c = double(pt[j].c);
      q[j] = du < 0 ? rho_half * (cfg.c_quad * cfg.c_quad * du * du - cfg.c_linear * c * du) : 0.0;
      Mat3<Real> L = Mat3<Real>::Zero();
      L(0, 0) = Real(std::log(dx_new / dx_old) / dt);
      material::step_point(model, L, Real(dt), pt[j], st[j]);
      pt[j].e -= Real(q[j] * double(L(0, 0)) * dt / rho_half);
      if (j >= nf) r.peak_tension[j - nf] = std::max(r.peak_tension[j - nf], sigma(j));
    }
    t += dt;
    ++r.steps;
    if (!r.gauges.empty()) {
      r.gauge_time.push_back(t);
      for (auto& g : r.gauges) {
        const int j = nf + std::clamp(int((wt - g.depth) / r.zone_thickness), 0, nt - 1);
        g.sigma_xx.push_back(sigma(j));
        g.velocity.push_back(0.5 * (u[left(j)] + u[left(j) + 1]));
        g.damage.push_back(double(model.damage(st[j])));
        g.plastic_strain.push_back(double(material::detail::plastic_strain_of(model, st[j])));
      }
    }
    dt_old = dt;
    dt = time_step();
    if (!(std::isfinite(dt) && dt > 1e-9 * cfg.end_time / nt))
      throw HealthError(
          fmt::format("lagrangian 1d: the time step collapsed to {:g} s at t = {:g} "
                      "s, step {} (a zone inverted or its state is not finite)",
                      dt, t, r.steps));
  }
  totals(r.momentum, r.energy);
  for (int j = nf; j < nz; ++j) {
    r.depth.push_back(wt - (j - nf + 0.5) * r.zone_thickness);
    r.damage.push_back(double(model.damage(st[j])));
    r.plastic_strain.push_back(double(material::detail::plastic_strain_of(model, st[j])));
  }
  return r;
}

/// \brief Zones of the target whose final damage is at least `level` [-].
struct DamageBand {
  std::size_t zones = 0;                                     ///< how many
  double width = 0;                                          ///< zones x zone thickness [m]
  double extent = 0;                                         ///< shallowest to deepest, whole [m]
  double centre = std::numeric_limits<double>::quiet_NaN();  ///< mean depth [m]; NaN if none
};

/// \brief The band of damage >= `level`: D = 1 (level 1) is the failed band, whose centre is the
/// spall plane; level 0.5 the mean-D >= 0.5 band (in 1D a row is one zone).
inline DamageBand damage_band(const Lagrangian1dResult& r, double level) {
  DamageBand b;
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t j = 0; j < r.damage.size(); ++j)
    if (r.damage[j] >= level) {
      ++b.zones, sum += r.depth[j];
      lo = std::min(lo, r.depth[j]), hi = std::max(hi, r.depth[j]);
    }
  if (b.zones == 0) return b;
  b.width = double(b.zones) * r.zone_thickness;
  b.extent = hi - lo + r.zone_thickness;
  b.centre = sum / double(b.zones);
  return b;
}

/// \brief Distance of the spall plane from the free surface [m]: the centre of the failed
/// (D = 1) zones; NaN when none failed.
inline double spall_plane(const Lagrangian1dResult& r) {
  return damage_band(r, 1.0).centre;
}

/// \brief The largest tension sigma_xx any target zone carried [Pa].
inline double peak_tension(const Lagrangian1dResult& r) {
  return *std::max_element(r.peak_tension.begin(), r.peak_tension.end());
}

}  // namespace shatter::analysis
