// SPDX-License-Identifier: MIT
// The deep-target case (chapter section 7.5, fig. 7.13) at a coarse spacing: the checks A1-A7 of
// shared/reference/impact-cases.md §6(A), from physics that does not depend on the run (wave
// speeds, causality, the elastic-plastic bar, energy conservation). The default spacing's
// figures are in the closing note of the deep-target work; here 1 mm (4 spacings per 4 mm,
// 3,850 particles in the half model), 5 s on one core.
#include <catch2/catch.hpp>

#include <cmath>

#include "deep_target/case.hpp"

using namespace shatter;

namespace {

const cases::DeepTargetResult& coarse_run() {
  static const cases::DeepTargetResult r = [] {
    cases::DeepTargetConfig cfg;
    cfg.spacing = 1e-3;
    return cases::run_deep_target(cfg);
  }();
  return r;
}

const cases::DeepSnapshot* snapshot_at(const cases::DeepTargetResult& r, double t) {
  for (const auto& s : r.snapshots)
    if (std::abs(s.requested_s - t) < 1e-9) return &s;
  return nullptr;
}

/// Largest drift of the total momentum over the run, relative to sum m |v| at the start.
struct MomentumWatch {
  double p0 = 0, worst = 0, scale = 0;
  bool first = true;
  template <class Sim>
  void on_step(const Sim& sim) {
    const auto& ps = sim.particles();
    Vec<2, double> p = Vec<2, double>::Zero();
    double s = 0;
    for (std::size_t i = 0; i < sim.owned(); ++i) {
      p += ps.m[i] * ps.v[i];
      s += ps.m[i] * ps.v[i].norm();
    }
    if (first) p0 = p[1], scale = s, first = false;
    worst = std::max({worst, std::abs(p[0]) / scale, std::abs(p[1] - p0) / scale});
  }
};

}  // namespace

TEST_CASE("Deep target at 1 mm: A1-A7 of impact-cases.md and no pass-through", "[impact]") {
  // One run (5 s on one core), every check on it.
  const auto& r = coarse_run();
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target: the run reaches 20 us without the health check stopping it");
    INFO(r.health_failure);
    CHECK(r.health_failure.empty());
    CHECK(r.gauge_time.back() == Approx(20e-6));
    // The step did not collapse: failed particles are no runaways.
    CHECK(r.min_dt_s > 0.5 * r.first_dt_s);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A1: the compressive front reaches the rear face at H / C_l");
    // H / C_l = 50 mm / 12.19 km/s = 4.10 us. An SPH front is smeared over a few smoothing
    // lengths about the true one (its first motion runs ahead, and a 2D pulse that decays
    // behind its front puts the half-peak crossing early): the exact arrival must lie inside
    // the numerical front, i.e. within half its 10-90% rise time of the half-peak crossing.
    // Measured at 1 mm: 3.78 us, rise 0.80 us.
    const double expected = 50e-3 / r.cl_target;
    CHECK(expected == Approx(4.10e-6).epsilon(0.005));
    CHECK(r.rear_rise_time_s < 1.0e-6);
    CHECK(std::abs(r.rear_arrival_s - expected) <= 0.5 * r.rear_rise_time_s);
    // No motion at all before the wave could have arrived, less the front's width.
    CHECK(r.rear_first_motion_s > expected - r.rear_rise_time_s - 0.5e-6);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A2: no damage at distance r before r / C_l");
    // Causality with one kernel support of tolerance (2h / C_l).
    CHECK(r.causality_violations == 0);
    CHECK(r.causality_margin_s > 0);
    CHECK(r.damage_apparent_speed < r.cl_target * 1.1);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A3: the rear face spalls after the wave arrives, visibly by 8 us");
    CHECK(bool(r.rear_spall_onset_s));
    if (!(r.rear_spall_onset_s)) break;
    const double arrival = 50e-3 / r.cl_target;
    CHECK(*r.rear_spall_onset_s > arrival - 0.5 * r.rear_rise_time_s);
    CHECK(*r.rear_spall_onset_s < 6e-6);
    CHECK_FALSE(r.rear_half_failed_before_arrival);
    // Visible at 8 us: a layer of failed particles within a quarter depth of the rear face on the
    // axis, at least 5 mm long.
    const auto* s8 = snapshot_at(r, 8e-6);
    CHECK(bool(s8));
    if (!(s8)) break;
    double reach = 0;
    for (std::size_t i = 0; i < s8->x.size(); ++i)
      if (s8->body[i] == 1 && s8->damage[i] >= 1 && s8->y[i] < -0.75 * 50e-3)
        reach = std::max(reach, std::abs(s8->x[i]));
    CHECK(reach > 5e-3);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A4: a cone crack at 5 us at 55-75 degrees from the axis");
    // Florence's cone: atan 2 = 63.4 degrees; measured cones in ceramics 60-70 degrees.
    CHECK(bool(r.cone_half_angle_deg));
    if (!(r.cone_half_angle_deg)) break;
    CHECK(*r.cone_half_angle_deg >= 55.0);
    CHECK(*r.cone_half_angle_deg <= 75.0);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A5: the projectile dwells and mushrooms");
    // Tate: 1/2 rho v^2 + Y = 3.2 GPa is far below the intact SiC strength, so the steel nose
    // penetrates at most about 1 mm by 5 us while its face widens.
    const auto* s5 = snapshot_at(r, 5e-6);
    CHECK(bool(s5));
    if (!(s5)) break;
    CHECK(s5->penetration_m <= 1e-3);
    CHECK(s5->face_growth_m >= 2e-3);  // two spacings wider on each side
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A6: the projectile's rear face slows in a first step of 55-75 m/s");
    // The elastic precursor (plane strain: axial stress 1.12 Y) reflects at the free rear face,
    // which drops by 2 sigma / (rho c0) = 55-75 m/s; +-25% for rate dependence and smoothing.
    CHECK(bool(!r.projectile_steps.empty()));
    if (!(!r.projectile_steps.empty())) break;
    const auto& first = r.projectile_steps.front();
    CHECK(first.before_m_per_s == Approx(715.0));
    CHECK(first.drop() >= 0.75 * 55.0);
    CHECK(first.drop() <= 1.25 * 75.0);
    // It cannot come before the elastic wave crossed the strip: L / c_l(steel) = 3.4 us.
    CHECK(first.time_s > 20e-3 / 5.9e3);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target A7: energy closes to 3% of the impact energy");
    // KE0 = 1/2 rho w L v^2 = 4.00e5 J/m for the whole strip.
    CHECK(r.kinetic_energy_0 == Approx(0.5 * 7830 * 10e-3 * 20e-3 * 715.0 * 715.0).epsilon(0.01));
    CHECK(r.energy_closure <= 0.03);
    // Plastic work and artificial heat are dissipation: positive and growing.
    CHECK(r.energies.back().plastic_work > 0);
    CHECK(r.energies.back().kinetic < r.energies.front().kinetic);
  } while (false);
  do {  // a failed precondition skips the rest of this check only
    INFO("Deep target: no pass-through between bodies and across separated springs");
    CHECK(r.min_contact_distance > 0.5);
    CHECK(r.broken_springs > 0);
    CHECK(r.failed_springs > r.broken_springs);  // most failed springs still carry compression
  } while (false);
}

TEST_CASE("Deep target, full model: momentum across contact is conserved to round-off",
          "[impact]") {
  // Without the symmetry plane nothing external acts: the total momentum of projectile and
  // target stays at its initial value while contact, friction and springs act.
  cases::DeepTargetConfig cfg;
  cfg.spacing = 1e-3;
  cfg.half = false;
  cfg.end_time = 3e-6;
  cfg.friction = 0.3;
  cfg.snapshots = {};
  MomentumWatch mom;
  const auto r = cases::run_deep_target(cfg, mom);
  REQUIRE(r.health_failure.empty());
  CHECK(mom.worst < 1e-12);
}

TEST_CASE("Deep target: bad input is rejected naming the option", "[impact]") {
  cases::DeepTargetConfig cfg;
  cfg.spacing = 1e-3;
  cfg.target_depth = 2e-3;
  CHECK_THROWS_WITH(cases::run_deep_target(cfg), Catch::Contains("--target-depth"));
  cfg = {};
  cfg.snapshots = {30e-6};
  CHECK_THROWS_WITH(cases::run_deep_target(cfg), Catch::Contains("--snapshots"));
  cfg = {};
  cfg.projectile_material = "steel";
  CHECK_THROWS_WITH(cases::run_deep_target(cfg), Catch::Contains("valid presets"));
}
