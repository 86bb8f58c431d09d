// SPDX-License-Identifier: MIT
#pragma once
// The colliding rubber rings of the stress tests (tests/stress/stress_scenes.hpp).
#include "stress_common.hpp"

namespace stress {

using namespace shatter;

// Colliding rubber rings (Gray, Monaghan & Swift 2001; PySPH examples/solid_mech/
// rings.py): two rings, inner radius 0.03 m, outer 0.04 m, centres 0.082 m apart (a 2 mm gap),
// E = 1e7 Pa, nu = 0.3975, rho0 = 1 kg/m^3 (Gray's units), each moving towards the other at
// 0.059 c0, c0 = sqrt(K / rho0) = 4032 m/s (238 m/s). Gray et al. needed artificial stress to
// keep standard SPH from clumping in the tension after the bounce; here ordinary SPH (all
// neighbours, list rebuilt every step) with the Randles-Libersky gradient correction and no
// artificial stress, the rings meeting through penalty contact, no bonds.

/// \brief The rings' set-up, SI units.
struct RingsConfig {
  double spacing = 1e-3;  ///< lattice spacing [m]; Gray / PySPH 0.5 mm
  double h_ratio = 1.5;   ///< smoothing length / spacing (PySPH: 1.5 with the cubic spline)
  double inner = 0.03, outer = 0.04, centre = 0.041;  ///< radii, |centre x| [m]
  double E = 1e7, nu = 0.3975, rho = 1.0;             ///< [Pa], [-], [kg/m^3]
  double mach = 0.059;                                ///< each ring's speed / c0 [-]
  double end_time = 3e-4;                             ///< [s]
  double alpha = 1.0, beta = 1.0;                     ///< Monaghan viscosity (PySPH: 1, 1)
  double cfl = 0.3;
  double c0() const { return std::sqrt(E / (3 * (1 - 2 * nu)) / rho); }  ///< sqrt(K/rho0) [m/s]
  double speed() const { return mach * c0(); }                           ///< [m/s]
};

/// \brief What a rings run gives back.
struct RingsResult : Outcome {
  double speed = 0;                ///< each ring's initial speed [m/s]
  double v_left = 0, v_right = 0;  ///< mean x-velocity of each ring at the end [m/s]
  double gap_end = 0;              ///< closest pair of the two rings at the end / spacing [-]
  double contact_end = 0;          ///< last time the rings were within one spacing [s]
  double min_same_end = 0;         ///< closest same-ring pair at the end / spacing [-]
  int pieces_left = 0, pieces_right = 0;  ///< connected pieces of each ring at the end
  std::vector<double> t, same, other;     ///< monitor history [s], [-], [-]
};

/// Connected pieces of body b at the end: particles closer than `link` [m] are connected.
template <class Sim>
int pieces(const Sim& sim, std::size_t b, double link) {
  const auto& ps = sim.particles();
  const auto& body = sim.bodies()[b];
  const std::size_t n = body.end - body.begin;
  std::vector<std::uint32_t> parent(n);
  for (std::size_t k = 0; k < n; ++k) parent[k] = std::uint32_t(k);
  auto find = [&](std::uint32_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  // O(n^2) over one ring: a few thousand particles, once per run.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((ps.x[body.begin + i] - ps.x[body.begin + j]).squaredNorm() < link * link)
        parent[find(std::uint32_t(i))] = find(std::uint32_t(j));
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) count += find(std::uint32_t(k)) == k;
  return count;
}

/// \brief The rings' scheme: ordinary SPH (all neighbours) with correction C (Randles-Libersky,
/// or sph::NoCorrection to show what the correction does), cubic spline, Monaghan viscosity,
/// penalty contact, no bonds.
template <class C = sph::RandlesLibersky, class I = sph::AllNeighbours, class H = sph::NoHourglass>
struct RingsScheme : SchemeDefaults<2> {
  using Kernel = kernel::CubicSpline;
  using Interaction = I;
  using Correction = C;
  using Hourglass = H;
};

template <class S>
RingsResult run_rings(const RingsConfig& cfg) {
  using V = Vec<2, double>;
  Simulation<S> sim;
  const auto model = material::make_elastic(cfg.rho, cfg.E, cfg.nu);
  RingsResult r;
  r.speed = cfg.speed();
  for (int side : {-1, 1}) {
    scene::Body<2> ring;
    ring.name = side < 0 ? "left ring" : "right ring";
    const V c(side * cfg.centre, 0.0);
    ring.shape = scene::disc<2>(c, cfg.outer) - scene::disc<2>(c, cfg.inner);
    ring.spacing = cfg.spacing;
    ring.h_ratio = cfg.h_ratio;
    ring.velocity = V(-side * r.speed, 0.0);
    sim.add_body(ring, model);
  }
  sim.viscosity = sph::MonaghanViscosity(cfg.alpha, cfg.beta);
  sim.integrator = time::Leapfrog(cfg.cfl);
  PairMonitor<2> mon(cfg.spacing, 10);
  observe::EnergyTally<2> energies(10);
  const auto start = std::chrono::steady_clock::now();
  try {
    sim.run(cfg.end_time, mon, energies);
  } catch (const HealthError& e) {
    r.status = "failed", r.stopped = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.particles = sim.particles().size();
  r.steps = sim.step_count();
  r.energy_closure = closure(energies.rows());
  r.min_same = mon.min_same() / cfg.spacing;
  r.min_other = mon.min_other() / cfg.spacing;
  r.max_speed = mon.max_speed() / r.speed;
  r.t = mon.time();
  for (double d : mon.same()) r.same.push_back(d / cfg.spacing);
  for (double d : mon.other()) r.other.push_back(d / cfg.spacing);
  r.gap_end = r.other.back();
  r.min_same_end = r.same.back();
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.other[k] < 1.0) r.contact_end = r.t[k];
  const auto& ps = sim.particles();
  for (std::size_t b = 0; b < 2; ++b) {
    double mv = 0, m = 0;
    for (std::size_t i = sim.bodies()[b].begin; i < sim.bodies()[b].end; ++i)
      mv += double(ps.m[i]) * double(ps.v[i][0]), m += double(ps.m[i]);
    (b == 0 ? r.v_left : r.v_right) = mv / m;
  }
  r.pieces_left = pieces(sim, 0, 1.5 * cfg.spacing);
  r.pieces_right = pieces(sim, 1, 1.5 * cfg.spacing);
  return r;
}

}  // namespace stress
