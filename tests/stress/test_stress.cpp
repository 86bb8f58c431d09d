// SPDX-License-Identifier: MIT
// Stability stress tests, the fast subset (issue 15, item 1): each scene of stress_scenes.hpp at
// a coarse spacing, a few seconds each at Release on one core. bench/stress_table runs the full
// set (three resolutions, four flyer velocities) and prints the table of bench/README.md. No
// test asserts on wall time. The bounds are stated beside each check with what was measured.
#include <catch2/catch.hpp>
#include <cmath>

#include "stress_scenes.hpp"

using namespace shatter;
using namespace stress;

namespace {
// The rubber rings at 2 mm (5 particles through the 10 mm wall; Gray et al. 2001 used 0.5 mm),
// ordinary SPH with the Randles-Libersky correction, to 300 us (run once, shared by the tests).
const RingsResult& coarse_rings() {
  static const RingsResult r = [] {
    RingsConfig cfg;
    cfg.spacing = 2e-3;
    cfg.end_time = 3e-4;
    return run_rings<RingsScheme<>>(cfg);
  }();
  return r;
}
}  // namespace

TEST_CASE("Rubber rings (Gray et al. 2001): they bounce and separate, energy closes", "[stress]") {
  const auto& r = coarse_rings();
  INFO(r.stopped);
  REQUIRE(r.healthy());  // no NaN, no runaway beyond 4x the impact speed, no step collapse
  // Penalty contact conserves energy, the viscous heat is in the internal energy: elastic
  // bodies close to the leapfrog's error (measured 1.6e-3 here, 1.1e-3 at 1 mm).
  CHECK(r.energy_closure < 0.01);
  // Bounced: both rings move apart at the end (measured -8.0 / +8.0 m/s of 238 m/s: most of the
  // impact energy stays in the rings' vibration), with no pair of the two rings within one
  // spacing (measured: last contact at 217 us, then no particle of one ring within 1.5
  // spacings of the other).
  CHECK(r.v_left < -1.0);
  CHECK(r.v_right > 1.0);
  CHECK(r.gap_end > 1.0);
  CHECK(r.contact_end < 0.25e-3);
  // Contact holds the rings apart: no particle of one ring closer than 0.8 spacings to the
  // other (the penalty spring's equilibrium is one spacing; measured 0.928).
  CHECK(r.min_other > 0.8);
  // The fastest particle stays within 2.5x the impact speed (measured 2.0: the rings' far
  // sides whip round as they flatten).
  CHECK(r.max_speed < 2.5);
  // Momentum: the rings' mean velocities are equal and opposite (symmetric set-up).
  CHECK(std::abs(r.v_left + r.v_right) < 1e-6 * r.speed);
}

// Gray et al. needed artificial stress to stop standard SPH clumping in the tension after the
// bounce; here the gradient correction is the only remedy, and it does not cure it: at 2 mm the
// closest pair of one ring falls from 0.79 spacings at 118 us to 0.26 at 173 us and 0.13 by
// 200 us, and each ring ends in 2 pieces (at 1 mm: 0.2 spacings at 54 us, 0.001 by 300 us, 3
// pieces; bench/README.md has the table). Kept as a known failure ([!shouldfail]): it passes
// while the clumping is there, and reports a failure once a change cures it, so that this note
// and the table are updated.
TEST_CASE("Rubber rings: no tensile clumping with the gradient correction alone (known failure)",
          "[stress][!shouldfail]") {
  const auto& r = coarse_rings();
  CHECK(r.min_same > 0.5);
  CHECK(r.pieces_left == 1);
  CHECK(r.pieces_right == 1);
}

TEST_CASE("Oscillating plate (Gray et al. 2001): period, decay and energy over 3 periods",
          "[stress]") {
  // 4 mm: 5 particles through H = 20 mm. Pseudo-spring SPH's stencil (fixed connectivity, the
  // correction, rate-form hourglass control), V_f = 0.01 (tip speed 0.57 m/s, tip amplitude
  // 23 mm = L / 9, small enough for the linear theory).
  PlateConfig cfg;
  cfg.spacing = 4e-3;
  cfg.end_time = 1.2;  // the crossings from T/2 on span 3 periods of the (longer) measured T
  const auto r =
      run_plate<PlateScheme<sph::RandlesLibersky, sph::FixedConnectivity, sph::RateHourglass>>(cfg);
  INFO(r.stopped);
  REQUIRE(r.healthy());
  // The theory: omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), T = 0.254 s (stress_scenes.hpp).
  CHECK(std::abs(cfg.omega() - 24.73) < 0.01);
  CHECK(std::abs(r.theory_period - 0.254) < 0.001);
  REQUIRE(r.periods >= 3);
  // The plate is too soft at 5 particles through its thickness: measured T = 0.306 s (+20.4%).
  // The issue asks for 5%; no spacing meets it (bench/README.md): +7.5% at 2 mm, where the
  // amplitude already falls to 0.83 per period, and at 1 mm the mode dies (0.17 per period).
  // Here: longer than the theory, by less than 25%. A sign error in the stress force leaves no
  // oscillation at all; a stress force 20% weak gives +35% (both tried: the test fails).
  CHECK(r.period > r.theory_period);
  CHECK(r.period < 1.25 * r.theory_period);
  // Decay: the amplitude falls by less than 5% per period (measured 0.992 per period); the
  // first peak within 20% of the theory's V_f c0 / omega (23.1 mm; measured 26.9 mm).
  CHECK(r.decay_per_period > 0.95);
  CHECK(r.decay_per_period <= 1.0);
  const double amplitude = r.tip_speed / cfg.omega();
  CHECK(std::abs(r.first_amplitude / amplitude - 1) < 0.2);
  // Elastic: total energy within 1% (measured 2.6e-5); no clumping (measured 0.974 spacings);
  // the clamp holds (its particles never move, so the fastest is the tip at the start).
  CHECK(r.energy_closure < 0.01);
  CHECK(r.min_same > 0.9);
  CHECK(r.max_speed < 1.05);
  CHECK(r.held == 5 * 4);  // 5 rows x ceil(2 x 1.3 + 1) = 4 columns
}

TEST_CASE("Flyer plate at 2000 m/s: no NaN, no runaway, no step collapse, energy closes",
          "[stress]") {
  cases::FlyerPlateConfig cfg;  // the chapter's SiC shot, 3.128 mm on 6.256 mm, 50 mm wide
  cfg.velocity = 2000;          // 13.5x the chapter's 148 m/s: about 40 GPa elastic
  cfg.spacing = 0.391e-3;       // 8 particles through the flyer (the chapter: 16)
  cfg.h_ratio = 1.5;            // as examples/flyer_plate
  SECTION("elastic SiC") {
    const auto r = run_flyer<FlyerElastic>(cfg, material::make_elastic(3215.0, 449e9, 0.16));
    INFO(r.stopped);
    REQUIRE(r.healthy());
    // Elastic: total energy within 1% (measured 9.7e-3; 1.7e-2 at 4 particles through the
    // flyer, 5.3e-3 at 16: the closure error halves with the spacing).
    CHECK(r.energy_closure < 0.01);
    // No clumping and no interpenetration (measured 0.825 and 0.907 spacings); the fastest
    // particle is the free surface's 1.08 v (the exact pulse: v).
    CHECK(r.min_same > 0.7);
    CHECK(r.min_other > 0.8);
    CHECK(r.max_speed < 1.2);
    CHECK(std::abs(r.arrival / r.exact_arrival - 1) < 0.1);  // measured -5%
  }
  SECTION("JH-1 SiC with pseudo-springs and failure") {
    const auto r = run_flyer<FlyerSpall>(cfg, material::presets::sic_jh1());
    INFO(r.stopped);
    REQUIRE(r.healthy());
    CHECK(r.broken_springs > 1000);  // measured 3278: the target fails through
    // With failure: kinetic + internal (plastic work and viscous heat are in it) + contact
    // within 5% (measured 1.8e-2).
    CHECK(r.energy_closure < 0.05);
    // Failed particles close up where springs break (measured 0.44 spacings; 0.063 at 16
    // particles through the flyer, where fragments meet through contact only), but never
    // cross the contact between flyer and target (measured 0.924).
    CHECK(r.min_same > 0.2);
    CHECK(r.min_other > 0.8);
    CHECK(r.max_speed < 1.2);  // measured 1.000: nothing outruns the flyer
  }
}

TEST_CASE("Jittered lattice: the flyer plate's error against the exact pulse stays bounded",
          "[stress]") {
  // 8 particles through the flyer, 148 m/s, elastic SiC; every particle moved by up to 10% of
  // the spacing along each axis (the impact rows keep their x, see stress::jitter).
  cases::FlyerPlateConfig cfg;
  cfg.spacing = 0.391e-3;
  cfg.h_ratio = 1.5;
  const auto sic = material::make_elastic(3215.0, 449e9, 0.16);
  auto check = [&](const FlyerOutcome& ref, const FlyerOutcome& jit) {
    INFO(jit.stopped);
    REQUIRE(ref.healthy());
    REQUIRE(jit.healthy());
    CHECK(jit.l1 <= jitter_l1_bound(ref.l1));  // within 25% of the lattice's (see the bound)
    CHECK(jit.energy_closure < 0.01);          // elastic: total energy within 1%
    CHECK(std::abs(jit.arrival / jit.exact_arrival - 1) < 0.05);
  };
  SECTION("all neighbours") {  // measured L1 0.155 against 0.144
    check(run_flyer<FlyerElasticAll>(cfg, sic), run_flyer<FlyerElasticAll>(cfg, sic, {0.1}));
  }
  SECTION("fixed connectivity, radius 2.1 spacings") {  // measured 0.157 against 0.140
    check(run_flyer<FlyerElastic>(cfg, sic, {0.0, true, 2.1}),
          run_flyer<FlyerElastic>(cfg, sic, {0.1, true, 2.1}));
  }
  // The default radius (sqrt 2 + 0.05 spacings) fails the bound: 0.256 against 0.129, the pulse
  // 7% late and its plateau at 111 of 148 m/s (bench/README.md). Not asserted here.
}
