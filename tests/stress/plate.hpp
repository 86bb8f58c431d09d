// SPDX-License-Identifier: MIT
#pragma once
// The oscillating plate of the stress tests (tests/stress/stress_scenes.hpp).
#include "stress_common.hpp"

namespace stress {

using namespace shatter;

// Gray's oscillating plate (Gray, Monaghan & Swift 2001; PySPH examples/solid_mech/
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
  double vf = 0.01;       ///< tip speed / c0 at t = 0 [-] (PySPH 0.05)
  double kl = 1.8751;     ///< k L of the first clamped-free mode [-]
  double end_time = 1.2;  ///< [s]: zero crossings from T/2 on span > 3 periods of a T 20% long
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

}  // namespace stress
