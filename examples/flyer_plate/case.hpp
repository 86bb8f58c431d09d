// SPDX-License-Identifier: MIT
#pragma once
// The flyer-plate case (chapter section 7.4): a flyer of thickness w hits a target of thickness
// ~2w of the same material; the target's free-surface velocity is the measured signal. Scene
// builder and case analysis (pullback, spall plane). Used by examples/flyer_plate, the
// verification tests and the accuracy benchmark, so all three run the same scene; not part of
// the installed library (CMake target shatter::cases).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <shatter/analysis/plate_impact.hpp>
#include <shatter/analysis/signal.hpp>
#include <shatter/contact/penalty.hpp>
#include <shatter/core/error.hpp>
#include <shatter/material/wave_speed.hpp>
#include <shatter/observe/energies.hpp>
#include <shatter/observe/probes.hpp>
#include <shatter/scene/body.hpp>
#include <shatter/solver/simulation.hpp>

namespace cases {

using namespace shatter;
using analysis::ElasticPlateImpact;
using material::longitudinal_speed;

/// \brief The spall signal of a free-surface history: plateau, first minimum after it, pullback.
struct Pullback {
  double plateau = 0;          ///< mean velocity over the middle half of the first pulse [m/s]
  double minimum = 0;          ///< first minimum after the plateau [m/s]
  double time_of_minimum = 0;  ///< [s]
  bool recovered = false;      ///< the velocity rose again after the minimum (a spall signal)
  double pullback() const { return plateau - minimum; }  ///< Delta v_sp [m/s]
};

/// \brief Finds the pullback of a free-surface history (t, v) whose first pulse arrives at t1
/// and lasts tau [s] (from the exact elastic solution of the same geometry).
///
/// Plateau: the mean over [t1 + tau/4, t1 + 3 tau/4], away from the rounded fronts. Minimum:
/// in [t1 + 3 tau/4, t1 + 3 tau/2], the lowest velocity before the history rises again by more
/// than `recovery` [m/s] above it (the spall signal, Dandekar & Bartkowski 2001). Without such a
/// rise in the window (no spall: the free surface comes to rest until the pulse, ringing in the
/// target, returns after 2 wt/C_l >= 2 tau) the lowest velocity in the window.
inline Pullback find_pullback(const std::vector<double>& t, const std::vector<double>& v, double t1,
                              double tau, double recovery) {
  Pullback p;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t1 + 0.25 * tau && t[k] <= t1 + 0.75 * tau) {
      sum += v[k];
      ++n;
    }
  p.plateau = n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
  p.minimum = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t1 + 0.75 * tau) continue;
    if (t[k] > t1 + 1.5 * tau) break;
    if (v[k] < p.minimum) {
      p.minimum = v[k];
      p.time_of_minimum = t[k];
    } else if (v[k] > p.minimum + recovery) {
      p.recovered = true;
      break;
    }
  }
  if (!std::isfinite(p.minimum)) p.minimum = std::numeric_limits<double>::quiet_NaN();
  return p;
}

/// \brief Flyer-plate geometry and numerics, SI units. Defaults: the chapter's SiC shot at
/// 148 m/s with 16 particles through the flyer (spacing 0.1955 mm, chapter section 7.4).
struct FlyerPlateConfig {
  double velocity = 148.0;             ///< impact velocity [m/s]
  double flyer_thickness = 3.128e-3;   ///< w [m]
  double target_thickness = 6.256e-3;  ///< 2w [m]
  double width = 50e-3;                ///< lateral extent in 2D [m] (free lateral edges)
  double spacing = 0.1955e-3;          ///< lattice spacing [m]
  double h_ratio = 1.2;                ///< smoothing length / spacing
  double end_time = 3.5e-6;            ///< [s]
  double alpha = 1.0, beta = 1.0;      ///< Monaghan viscosity
  double cfl = 0.3;                    ///< Courant number
  double contact_kappa = 1.0;          ///< penalty contact stiffness factor
  /// End of the L1 window [s]; 0 selects min(end time, 6w/C_l, arrival of the edge release on
  /// the centre line in 2D).
  double l1_window = 0.0;

  void validate(int dim) const {
    const char* w = "flyer plate";
    require_positive(w, "velocity", velocity, "m/s");
    require_positive(w, "spacing", spacing, "m");
    require(flyer_thickness >= 2 * spacing, w, "flyer thickness", flyer_thickness,
            fmt::format("[2 spacings = {:g}, inf)", 2 * spacing), "m");
    require(target_thickness >= flyer_thickness, w, "target thickness", target_thickness,
            fmt::format("[flyer thickness = {:g}, inf)", flyer_thickness), "m");
    if (dim > 1)
      require(width >= 4 * spacing, w, "width", width,
              fmt::format("[4 spacings = {:g}, inf)", 4 * spacing), "m");
    require(h_ratio > 0.5 && h_ratio <= 4.0, w, "h-ratio (h / spacing)", h_ratio, "(0.5, 4]");
    require_positive(w, "end time", end_time, "s");
    require(alpha >= 0, w, "alpha", alpha, "[0, inf)");
    require(beta >= 0, w, "beta", beta, "[0, inf)");
    require(cfl > 0 && cfl <= 1, w, "cfl", cfl, "(0, 1]");
    require_positive(w, "contact kappa", contact_kappa);
  }
};

/// \brief What one flyer-plate run gives back.
template <int Dim>
struct FlyerPlateResult {
  std::vector<double> time, velocity;              ///< free-surface history [s], [m/s]
  std::vector<double> flyer_time, flyer_velocity;  ///< flyer mean velocity [s], [m/s]
  std::vector<observe::EnergyRecord> energies;
  std::vector<Vec<Dim, double>> momentum;
  ElasticPlateImpact exact;  ///< exact elastic solution for the same geometry
  std::size_t particles = 0, steps = 0, probe_particles = 0, correction_fallbacks = 0;
  std::size_t contact_searches = 0;  ///< contact-candidate searches over the run
  double wall_time_s = 0;
  double l1_window_s = 0;     ///< the L1 error is taken over [0, l1_window_s]
  double l1_error = 0;        ///< normalised L1 error against the exact elastic solution
  double arrival_time_s = 0;  ///< free surface at half the impact velocity, rising
  double peak_velocity = 0;
  Pullback pullback;           ///< plateau, first minimum, Delta v_sp
  double spall_stress_pa = 0;  ///< 0.5 rho0 C_l Delta v_sp (acoustic approximation) [Pa]
  /// Distance of the spall plane from the target's free surface [m]; NaN when none formed:
  /// the median position of the target's broken springs within a quarter width of the centre.
  double spall_plane_position_m = std::numeric_limits<double>::quiet_NaN();
  std::size_t broken_springs = 0;
  double max_damage = 0;  ///< largest particle damage at the end
  /// Final state, per particle: position, damage, intact spring fraction, body.
  std::vector<Vec<Dim, double>> final_x;
  std::vector<double> final_damage, final_intact;
  std::vector<int> final_body;
};

/// \brief Runs the flyer-plate scene with scheme S and material `model` for flyer and target.
/// Extra observers (snapshots, progress) are called beside the built-in probes.
template <class S, class Model, class... Obs>
FlyerPlateResult<S::dim> run_flyer_plate(const FlyerPlateConfig& cfg, const Model& model,
                                         Obs&... extra) {
  constexpr int dim = S::dim;
  using V = Vec<dim, double>;
  cfg.validate(dim);
  Simulation<S> sim;
  if constexpr (S::Viscosity::enabled) sim.viscosity = sph::MonaghanViscosity(cfg.alpha, cfg.beta);
  if constexpr (S::Contact::enabled) sim.contact = contact::PenaltyContact(cfg.contact_kappa);
  sim.integrator = time::Leapfrog(cfg.cfl);

  scene::Body<dim> flyer, target;
  flyer.name = "flyer";
  target.name = "target";
  // Whole numbers of rows, laid from the impact plane x = 0 outwards, so the facing rows are one
  // spacing apart at t = 0 whatever the spacing (a thickness that is no multiple of it must not
  // leave a gap at the impact face), and centred across the width.
  const double s = cfg.spacing;
  const double half_width = 0.5 * std::max(1L, std::lround(cfg.width / s)) * s;
  flyer.box.lo = V::Constant(-half_width);
  flyer.box.hi = V::Constant(half_width);
  target.box = flyer.box;
  flyer.box.lo[0] = -double(std::max(1L, std::lround(cfg.flyer_thickness / s))) * s;
  flyer.box.hi[0] = 0.0;
  target.box.lo[0] = 0.0;
  target.box.hi[0] = double(std::max(1L, std::lround(cfg.target_thickness / s))) * s;
  flyer.spacing = target.spacing = cfg.spacing;
  flyer.h_ratio = target.h_ratio = cfg.h_ratio;
  flyer.velocity = V::Zero();
  flyer.velocity[0] = cfg.velocity;
  sim.add_body(flyer, model);
  const std::size_t tb = sim.add_body(target, model);

  observe::FreeSurfaceProbe probe(tb);
  observe::BodyMeanVelocity flyer_v(0);
  observe::EnergyTally<dim> energies(10);
  const auto start = std::chrono::steady_clock::now();
  sim.run(cfg.end_time, probe, flyer_v, energies, extra...);
  FlyerPlateResult<dim> r;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.time = probe.time();
  r.velocity = probe.velocity();
  r.flyer_time = flyer_v.time();
  r.flyer_velocity = flyer_v.velocity();
  r.energies = energies.rows();
  r.momentum = energies.momentum();
  r.particles = sim.particles().size();
  r.steps = sim.step_count();
  r.probe_particles = probe.particles();
  r.correction_fallbacks = sim.correction_fallbacks();
  r.contact_searches = sim.contact_searches();
  // Exact solution with the lattice's actual thicknesses (rows x spacing).
  const double w = std::lround(cfg.flyer_thickness / cfg.spacing) * cfg.spacing;
  const double wt = std::lround(cfg.target_thickness / cfg.spacing) * cfg.spacing;
  r.exact = {cfg.velocity, w, wt, longitudinal_speed(model)};
  // 1D strain holds on the centre line until release from the free lateral edges arrives.
  double window = std::min(cfg.end_time, 6.0 * w / r.exact.cl);
  if constexpr (dim > 1) {
    const double t_edge =
        std::sqrt(wt * wt + std::pow(0.5 * cfg.width - cfg.spacing, 2)) / r.exact.cl;
    window = std::min(window, t_edge);
  }
  if (cfg.l1_window > 0) window = cfg.l1_window;
  r.l1_window_s = window;
  r.l1_error = analysis::l1_error(r.time, r.velocity, r.exact, 0.0, window);
  r.arrival_time_s = analysis::first_crossing(r.time, r.velocity, 0.5 * cfg.velocity);
  for (double v : r.velocity) r.peak_velocity = std::max(r.peak_velocity, v);
  // Spall signal: a rise of 5% of the impact velocity after the minimum counts as recovery.
  r.pullback = find_pullback(r.time, r.velocity, r.exact.arrival(), r.exact.pulse_length(),
                             0.05 * cfg.velocity);
  r.spall_stress_pa = 0.5 * double(model.reference_density()) * r.exact.cl * r.pullback.pullback();
  r.broken_springs = sim.broken_springs();
  const auto& ps = sim.particles();
  const auto damage = sim.damage_field();
  const auto intact = sim.intact_fraction();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    r.final_x.push_back(ps.x[i].template cast<double>());
    r.final_damage.push_back(double(damage[i]));
    r.final_intact.push_back(double(intact[i]));
    r.final_body.push_back(int(ps.body[i]));
    r.max_damage = std::max(r.max_damage, double(damage[i]));
  }
  if constexpr (S::Bonds::enabled) {
    // Midpoints of the target's broken springs near the centre line; the rear face from the
    // probe particles' current positions (the scab moves rigidly, distances are kept).
    const auto& pl = sim.pairs();
    const auto& f = sim.springs().f;
    std::vector<double> mids;
    double rear = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.body[i] == tb) rear = std::max(rear, double(ps.x[i][0]));
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.body[i] != tb) continue;
      for (std::uint32_t k = pl.begin(i); k < pl.end(i); ++k) {
        const std::uint32_t j = pl.index[k];
        if (j < i || f[k] > 0 || ps.body[j] != tb) continue;
        const Vec<dim, double> mid = 0.5 * (ps.x[i] + ps.x[j]).template cast<double>();
        bool central = true;
        for (int d = 1; d < dim; ++d) central = central && std::abs(mid[d]) <= 0.25 * cfg.width;
        if (central) mids.push_back(mid[0]);
      }
    }
    if (!mids.empty()) {
      std::nth_element(mids.begin(), mids.begin() + mids.size() / 2, mids.end());
      r.spall_plane_position_m = rear + 0.5 * cfg.spacing - mids[mids.size() / 2];
    }
  }
  return r;
}

}  // namespace cases
