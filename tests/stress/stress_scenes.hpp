// SPDX-License-Identifier: MIT
#pragma once
// Stability stress scenes (issue 15, item 1), shared by the fast test subset
// (tests/stress/test_stress.cpp) and the full table (bench/stress_table.cpp): Gray, Monaghan &
// Swift's colliding rubber rings and oscillating plate (CMAME 190 (2001) 6641-6662; the set-ups
// as PySPH reproduces them, shared/reference/physics-notes.md section 5 items 2 and 3), the
// flyer plate of examples/flyer_plate at several velocities and spacings, and a jittered
// lattice. Each run reports what a user of an SPH code fears: the health-check verdict (NaN,
// runaway, step collapse), the energy closure, the closest approach of two particles (tensile
// clumping shows as pairs far closer than the lattice spacing) and the fastest particle against
// the impact velocity. SI units throughout.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <shatter/bond/pseudo_spring.hpp>
#include <shatter/bond/rules.hpp>
#include <shatter/core/error.hpp>
#include <shatter/kernel/cubic_spline.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/observe/energies.hpp>
#include <shatter/scene/body.hpp>
#include <shatter/scene/shape.hpp>
#include <shatter/solver/simulation.hpp>

#include "flyer_plate/case.hpp"

namespace stress {

using namespace shatter;

/// \brief Closest approach of two particles and the fastest particle, sampled every `interval`
/// steps (and at start and end) over the owned particles: pairs in one body (tensile clumping)
/// and in different bodies (contact) apart. Pairs are found on a grid of cells 1.5 spacings
/// wide, so distances above 1.5 spacings read as 1.5 spacings.
template <int Dim>
class PairMonitor {
 public:
  PairMonitor(double spacing, std::size_t interval = 10)
      : s_(spacing), interval_(interval ? interval : 1) {}

  template <class Sim>
  void on_start(const Sim& sim) {
    sample(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (sim.step_count() % interval_ == 0) sample(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    sample(sim);
  }

  /// Smallest distance between two particles of one body over the run [m].
  double min_same() const { return min_same_; }
  /// Smallest distance between particles of different bodies over the run [m].
  double min_other() const { return min_other_; }
  /// Largest particle speed over the run [m/s].
  double max_speed() const { return max_speed_; }
  /// Per sample: time [s], closest same-body and other-body pair [m].
  const std::vector<double>& time() const { return t_; }
  const std::vector<double>& same() const { return same_; }
  const std::vector<double>& other() const { return other_; }

 private:
  template <class Sim>
  void sample(const Sim& sim) {
    const auto& ps = sim.particles();
    const std::size_t n = sim.owned();
    const double cell = 1.5 * s_;
    // Cell keys, 21 bits a coordinate (a runaway that leaves the grid is the health check's).
    auto coord = [&](double x) {
      return std::int64_t(std::clamp(std::floor(x / cell), -1e6, 1e6)) + (std::int64_t(1) << 20);
    };
    auto key = [](std::int64_t a, std::int64_t b, std::int64_t c) {
      return (a << 42) | (b << 21) | c;
    };
    std::vector<std::pair<std::int64_t, std::uint32_t>> cells(n);
    std::vector<std::array<std::int64_t, 3>> ci(n);
    double vmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::array<std::int64_t, 3> c{coord(0), coord(0), coord(0)};
      for (int d = 0; d < Dim; ++d) c[d] = coord(double(ps.x[i][d]));
      ci[i] = c;
      cells[i] = {key(c[0], c[1], c[2]), std::uint32_t(i)};
      vmax = std::max(vmax, double(ps.v[i].norm()));
    }
    std::sort(cells.begin(), cells.end());
    double same = cell, other = cell;
    const int r1 = Dim > 1 ? 1 : 0, r2 = Dim > 2 ? 1 : 0;
    for (std::size_t i = 0; i < n; ++i)
      for (int a = -1; a <= 1; ++a)
        for (int b = -r1; b <= r1; ++b)
          for (int c = -r2; c <= r2; ++c) {
            const std::int64_t k = key(ci[i][0] + a, ci[i][1] + b, ci[i][2] + c);
            auto it = std::lower_bound(cells.begin(), cells.end(), std::pair{k, std::uint32_t(0)});
            for (; it != cells.end() && it->first == k; ++it) {
              const std::uint32_t j = it->second;
              if (j <= i) continue;
              const double d = double((ps.x[i] - ps.x[j]).norm());
              if (ps.body[i] == ps.body[j])
                same = std::min(same, d);
              else
                other = std::min(other, d);
            }
          }
    t_.push_back(double(sim.time()));
    same_.push_back(same);
    other_.push_back(other);
    min_same_ = std::min(min_same_, same);
    min_other_ = std::min(min_other_, other);
    max_speed_ = std::max(max_speed_, vmax);
  }

  double s_;
  std::size_t interval_;
  double min_same_ = std::numeric_limits<double>::infinity();
  double min_other_ = std::numeric_limits<double>::infinity();
  double max_speed_ = 0;
  std::vector<double> t_, same_, other_;
};

/// \brief A clamp: the particles that lie at x < x_below when the first forces are evaluated
/// have their acceleration set to zero after every other force, so a clamp that starts at rest
/// stays at rest exactly (its velocity is held at zero, it never moves). It still takes part in
/// every pair sum, so the free particles next to it see a solid root. Held particles do no
/// work (v = 0), so the energy of the rest closes as without the clamp; energy() and work()
/// are 0. Particles are found by their creation id, so re-sorting does not lose them.
template <int Dim>
class Clamp {
 public:
  static constexpr bool enabled = true;
  static constexpr const char* name = "clamp (held particles)";
  double x_below = 0;  ///< [m]

  double add_forces(Particles<Dim, double>& ps, std::span<const double>, double) {
    if (held_.empty()) {
      std::uint32_t idmax = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) idmax = std::max(idmax, ps.id[i]);
      held_.assign(idmax + 1, 0);
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.x[i][0] < x_below) held_[ps.id[i]] = 1;
    }
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.id[i] < held_.size() && held_[ps.id[i]]) ps.a[i].setZero();
    return std::numeric_limits<double>::infinity();
  }
  double energy(const Particles<Dim, double>&, std::span<const double>) const { return 0.0; }
  double work() const { return 0.0; }
  std::size_t held() const { return std::size_t(std::count(held_.begin(), held_.end(), 1)); }

 private:
  std::vector<std::uint8_t> held_;
};

/// What every stress run reports (one row of the table).
struct Outcome {
  std::string status = "completed";  ///< "completed" or "failed" (health check)
  std::string stopped;               ///< the health check's message when failed
  std::size_t particles = 0, steps = 0;
  double energy_closure = 0;  ///< max |E(t) - E(0)| / E(0), E = kinetic + internal + contact
  double min_same = 0;        ///< closest pair in one body / spacing, over the run [-]
  double min_other = 0;       ///< closest pair of different bodies / spacing [-]
  double max_speed = 0;       ///< fastest particle / impact (or initial peak) speed [-]
  double wall_s = 0;
  bool healthy() const { return status == "completed"; }
};

/// Largest relative departure of the total energy from its first value (no boundary work in
/// these scenes; a held clamp does none).
inline double closure(const std::vector<observe::EnergyRecord>& rows) {
  double worst = 0;
  for (const auto& e : rows)
    worst = std::max(worst, std::abs(e.total() - e.boundary_work - rows.front().total()));
  return rows.empty() || rows.front().total() == 0 ? 0.0 : worst / std::abs(rows.front().total());
}

// ---------------------------------------------------------------------------------------------
// Colliding rubber rings (Gray, Monaghan & Swift 2001, section 6.2; PySPH examples/solid_mech/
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

// ---------------------------------------------------------------------------------------------
// Gray's oscillating plate (Gray, Monaghan & Swift 2001, section 6.1; PySPH examples/solid_mech/
// oscillating_plate_gray.py): a plate L = 0.2 m long and H = 0.02 m thick, clamped at x = 0,
// E = 2e6 Pa, nu = 0.3975, rho = 1000 kg/m^3, set moving in its first bending mode
//   v_y(x) = V_f c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q,
//   M = sin kL + sinh kL, N = cos kL + cosh kL, Q = 2 (cos kL sinh kL - sin kL cosh kL),
// c0 = sqrt(E / (3 (1 - 2 nu) rho)) = 57.03 m/s, kL = 1.8751 (the first root of
// cos kL cosh kL = -1, the clamped-free beam). The tip starts at V_f c0 (the shape is 1 there).
// Theory (Euler-Bernoulli in plane strain: bending stiffness E H^3 / (12 (1 - nu^2)) per unit
// depth, mass rho H per unit length and depth):
//   omega^2 = E H^2 k^4 / (12 rho (1 - nu^2))
// k = 1.8751 / 0.2 = 9.3755 1/m, k^4 = 7726.2 1/m^4, E H^2 = 800 N, 12 rho (1 - nu^2) = 10104.1
// kg/m^3, so omega^2 = 611.7 1/s^2, omega = 24.73 rad/s and T = 2 pi / omega = 0.254 s
// (physics-notes section 5 item 2). The clamp: the plate continues to x < 0 over a root of
// particles held at rest (Clamp above); the free length L starts at the root's face x = 0.

/// \brief The plate's set-up, SI units.
struct PlateConfig {
  double length = 0.2, thickness = 0.02;  ///< free length L, thickness H [m]
  double spacing = 4e-3;                  ///< [m]; Gray / PySPH 2 mm
  double h_ratio = 1.3;                   ///< PySPH: 1.3 (cubic spline)
  double E = 2e6, nu = 0.3975, rho = 1000;
  double vf = 0.01;                ///< tip speed / c0 at t = 0 [-] (PySPH 0.05)
  double kl = 1.8751;              ///< k L of the first clamped-free mode [-]
  double end_time = 0.8;           ///< [s], a little over 3 periods
  double alpha = 1.0, beta = 1.0;  ///< Monaghan viscosity (PySPH: 1, 1)
  double cfl = 0.3;
  double c0() const { return std::sqrt(E / (3 * (1 - 2 * nu) * rho)); }  ///< [m/s]
  /// omega from omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)) [rad/s] (see above).
  double omega() const {
    const double k = kl / length;
    return std::sqrt(E * thickness * thickness * std::pow(k, 4) / (12 * rho * (1 - nu * nu)));
  }
  double period() const { return 2 * std::numbers::pi / omega(); }  ///< [s]
  /// The mode's initial velocity v_y(x) [m/s] (0 on the clamp, x < 0).
  double mode_velocity(double x) const {
    if (x <= 0) return 0.0;
    const double k = kl / length, kL = kl;
    const double M = std::sin(kL) + std::sinh(kL), N = std::cos(kL) + std::cosh(kL);
    const double Q = 2 * (std::cos(kL) * std::sinh(kL) - std::sin(kL) * std::cosh(kL));
    return vf * c0() *
           (M * (std::cos(k * x) - std::cosh(k * x)) - N * (std::sin(k * x) - std::sinh(k * x))) /
           Q;
  }
};

/// \brief What a plate run gives back.
struct PlateResult : Outcome {
  double tip_speed = 0;      ///< initial tip speed V_f c0 [m/s]
  double theory_period = 0;  ///< [s]
  double period = 0;         ///< measured from the tip's zero crossings [s]; NaN if < 2
  double periods = 0;        ///< periods spanned by the crossings used [-]
  double first_amplitude = 0, last_amplitude = 0;  ///< first and last half-cycle peaks [m]
  double decay_per_period = 0;  ///< (last / first peak)^(1 / periods spanned) [-]
  std::size_t held = 0;         ///< clamp particles
  std::vector<double> t, tip;   ///< tip deflection history [s], [m]
};

/// \brief The plate's scheme: ordinary SPH (all neighbours) with the gradient correction, cubic
/// spline, Monaghan viscosity, the clamp.
template <class C = sph::RandlesLibersky, class I = sph::AllNeighbours, class H = sph::NoHourglass>
struct PlateScheme : SchemeDefaults<2> {
  using Kernel = kernel::CubicSpline;
  using Interaction = I;
  using Correction = C;
  using Hourglass = H;
  using Boundaries = Clamp<2>;
};

/// Mean y-displacement of the particles of the last column (the tip), by creation id.
class TipProbe {
 public:
  template <class Sim>
  void on_start(const Sim& sim) {
    const auto& ps = sim.particles();
    double xmax = -1e300;
    for (std::size_t i = 0; i < sim.owned(); ++i) xmax = std::max(xmax, double(ps.x[i][0]));
    for (std::size_t i = 0; i < sim.owned(); ++i)
      if (double(ps.x[i][0]) > xmax - 0.25 * double(sim.body_spacing()[0])) {
        ids_.push_back(ps.id[i]);
        y0_ += double(ps.x[i][1]);
      }
    y0_ /= double(ids_.size());
    std::sort(ids_.begin(), ids_.end());
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    record(sim);
  }
  const std::vector<double>& time() const { return t_; }
  const std::vector<double>& deflection() const { return y_; }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    const auto& ps = sim.particles();
    double y = 0;
    for (std::size_t i = 0; i < sim.owned(); ++i)
      if (std::binary_search(ids_.begin(), ids_.end(), ps.id[i])) y += double(ps.x[i][1]);
    t_.push_back(double(sim.time()));
    y_.push_back(y / double(ids_.size()) - y0_);
  }
  std::vector<std::uint32_t> ids_;
  double y0_ = 0;
  std::vector<double> t_, y_;
};

/// \brief Period and decay of a deflection history that starts at zero moving up: the zero
/// crossings after the first quarter period `t_skip` [s], linearly interpolated; the period is
/// twice the mean half-period between the first and last crossing; the peaks are the largest
/// |deflection| between successive crossings (the first from t = 0).
inline void measure_period(PlateResult& r, double t_skip) {
  std::vector<double> cross;
  for (std::size_t k = 1; k < r.t.size(); ++k) {
    if (r.t[k] < t_skip) continue;
    const double a = r.tip[k - 1], b = r.tip[k];
    if ((a > 0) != (b > 0) && a != b)
      cross.push_back(r.t[k - 1] + (r.t[k] - r.t[k - 1]) * a / (a - b));
  }
  r.period = std::numeric_limits<double>::quiet_NaN();
  if (cross.size() < 2) return;
  const double half = (cross.back() - cross.front()) / double(cross.size() - 1);
  r.period = 2 * half;
  r.periods = (cross.back() - cross.front()) / r.period;
  std::vector<double> peaks;
  double lo = 0;
  for (double c : cross) {
    double p = 0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.t[k] >= lo && r.t[k] < c) p = std::max(p, std::abs(r.tip[k]));
    peaks.push_back(p);
    lo = c;
  }
  r.first_amplitude = peaks.front();
  r.last_amplitude = peaks.back();
  const double span = double(peaks.size() - 1) / 2;  // periods between the first and last peak
  r.decay_per_period = span > 0 ? std::pow(r.last_amplitude / r.first_amplitude, 1 / span) : 1.0;
}

template <class S>
PlateResult run_plate(const PlateConfig& cfg) {
  Simulation<S> sim;
  const auto model = material::make_elastic(cfg.rho, cfg.E, cfg.nu);
  const double s = cfg.spacing;
  // The root: enough columns that no free particle's kernel reaches past it.
  const double root = std::ceil(S::Kernel::support * cfg.h_ratio + 1) * s;
  scene::Body<2> plate;
  plate.name = "plate";
  plate.box = {Vec<2, double>(-root, -0.5 * cfg.thickness),
               Vec<2, double>(cfg.length, 0.5 * cfg.thickness)};
  plate.spacing = s;
  plate.h_ratio = cfg.h_ratio;
  sim.add_body(plate, model);
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i][1] = cfg.mode_velocity(double(ps.x[i][0]));
  sim.boundaries.x_below = 0.0;
  sim.viscosity = sph::MonaghanViscosity(cfg.alpha, cfg.beta);
  sim.integrator = time::Leapfrog(cfg.cfl);
  PlateResult r;
  r.tip_speed = cfg.vf * cfg.c0();
  r.theory_period = cfg.period();
  PairMonitor<2> mon(s, 50);
  observe::EnergyTally<2> energies(50);
  TipProbe tip;
  const auto start = std::chrono::steady_clock::now();
  try {
    sim.run(cfg.end_time, mon, energies, tip);
  } catch (const HealthError& e) {
    r.status = "failed", r.stopped = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.particles = sim.particles().size();
  r.steps = sim.step_count();
  r.held = sim.boundaries.held();
  r.energy_closure = closure(energies.rows());
  r.min_same = mon.min_same() / s;
  r.min_other = std::numeric_limits<double>::quiet_NaN();
  r.max_speed = mon.max_speed() / r.tip_speed;
  r.t = tip.time();
  r.tip = tip.deflection();
  measure_period(r, 0.25 * r.theory_period);
  return r;
}

// ---------------------------------------------------------------------------------------------
// The flyer plate (examples/flyer_plate/case.hpp, chapter section 7.4): the chapter's SiC shot,
// 2D plane strain, at any velocity and spacing, elastic or JH-1 with pseudo-springs and failure;
// optionally on a lattice jittered before initialise().

/// 2D elastic flyer plate: the library's reference scheme (fixed connectivity, Randles-Libersky,
/// Monaghan viscosity, penalty contact).
struct FlyerElastic : SchemeDefaults<2> {};
/// 2D JH-1 with pseudo-springs (mean damage) and failure, as examples/flyer_plate runs it.
/// 2D elastic flyer plate with ordinary SPH (all neighbours, rebuilt every step).
struct FlyerElasticAll : SchemeDefaults<2> {
  using Interaction = sph::AllNeighbours;
};
struct FlyerSpall : SchemeDefaults<2> {
  using Materials = material::Set<material::JH1<material::Polynomial<double>>>;
  using Bonds = bond::PseudoSpring<bond::MeanDamage>;
};

/// \brief What a flyer run gives back.
struct FlyerOutcome : Outcome {
  double l1 = 0;             ///< normalised L1 difference from the exact elastic pulse [-]
  double l1_window = 0;      ///< [s]
  double arrival = 0;        ///< free-surface half-height arrival [s]
  double exact_arrival = 0;  ///< [s]
  std::size_t broken_springs = 0;
};

/// \brief Moves every particle by an independent uniform offset in [-a, a] per axis, a =
/// `fraction` x its body's spacing (seeded: the same lattice every run). With `keep_face`, the
/// particles within one spacing of the impact plane x = 0 keep their x: the facing rows stay one
/// spacing apart, as on the lattice, instead of starting inside each other's contact range
/// (a preloaded penalty spring; see the table's fully jittered row). Only before initialise()
/// (the lists and contact candidates are built from these positions).
template <class Sim>
void jitter(Sim& sim, double fraction, bool keep_face, unsigned seed = 15) {
  std::mt19937 gen(seed);
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double s = double(sim.body_spacing()[ps.body[i]]);
    std::uniform_real_distribution<double> u(-fraction * s, fraction * s);
    const bool face = keep_face && std::abs(double(ps.x[i][0])) < s;
    for (int d = 0; d < Sim::dim; ++d) {
      const double dx = u(gen);
      if (d > 0 || !face) ps.x[i][d] += dx;
    }
  }
}

/// \brief The bound on the L1 difference from the exact pulse of a run on a lattice jittered by
/// 10% of the spacing: within 25% of the unjittered run's `l1` (the same scheme and spacing).
/// Measured at 148 m/s, 0.391 mm (0.1955 mm): all neighbours 0.155 against 0.144, +8% (0.106
/// against 0.099, +7%); fixed connectivity with a radius of 2.1 spacings 0.157 against 0.140,
/// +12% (0.116 against 0.097, +20%); with the default radius (sqrt 2 + 0.05 spacings, the 8
/// nearest lattice points) 0.256 against 0.129, +98% (0.240 against 0.091): jitter pushes
/// diagonal neighbours out of the radius, the stencil thins, and the pulse arrives 7% (14%)
/// late with a plateau of 111 m/s instead of 148 m/s.
inline double jitter_l1_bound(double l1) {
  return 1.25 * l1;
}

/// \brief How a flyer run departs from the example's scene.
struct FlyerOptions {
  double jitter = 0.0;         ///< lattice jitter / spacing (stress::jitter) [-]
  bool keep_face = true;       ///< the impact rows keep their x (stress::jitter)
  double radius_factor = 0.0;  ///< fixed-connectivity radius / spacing; 0: the default
};

template <class S, class Model>
FlyerOutcome run_flyer(const cases::FlyerPlateConfig& cfg, const Model& model,
                       const FlyerOptions& opt = {}) {
  Simulation<S> sim;
  if constexpr (S::Interaction::fixed) sim.interaction.radius_factor = opt.radius_factor;
  const auto mats = cases::add_flyer_plate_bodies(sim, cfg, model, model);
  if (opt.jitter > 0) jitter(sim, opt.jitter, opt.keep_face);
  PairMonitor<S::dim> mon(cfg.spacing, 10);
  const auto r = cases::run_flyer_plate_in(cfg, sim, mats, mon);
  FlyerOutcome o;
  o.status = r.status, o.stopped = r.stopped;
  o.particles = r.particles, o.steps = r.steps, o.wall_s = r.wall_time_s;
  o.energy_closure = closure(r.energies);
  o.min_same = mon.min_same() / cfg.spacing;
  o.min_other = mon.min_other() / cfg.spacing;
  o.max_speed = mon.max_speed() / cfg.velocity;
  o.l1 = r.l1_difference;
  o.l1_window = r.l1_window_s;
  o.arrival = r.arrival_time_s;
  o.exact_arrival = r.exact.arrival();
  o.broken_springs = r.broken_springs;
  return o;
}

}  // namespace stress
