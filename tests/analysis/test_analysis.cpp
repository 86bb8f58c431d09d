// SPDX-License-Identifier: MIT
// The 1D Lagrangian reference of uniaxial strain (analysis/lagrangian_1d.hpp): a staggered-grid
// finite-difference flyer plate that runs the SPH solver's material-point update. Verified
// first against the exact elastic pulse (analysis/plate_impact.hpp), then run with JH-1 of
// chapter table 7.1 (the spall problem of section 7.4) and with a Johnson-Cook steel, whose
// two-wave structure has closed forms. The resolutions here are CI-sized; the finer study is
// bench/spall_reference.
//
// The exact pulse is built from E, nu and rho written in this file, never from the model under
// test, so an error in the model's wave speed cannot move both together.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "shatter/analysis/lagrangian_1d.hpp"
#include "shatter/analysis/plate_impact.hpp"
#include "shatter/analysis/signal.hpp"
#include "shatter/material/material_point.hpp"
#include "shatter/material/presets.hpp"
#include "shatter/material/strength/elastic.hpp"

using namespace shatter;

namespace {
// SiC of the chapter (section 7.4): rho 3215 kg/m^3, E 449 GPa, nu 0.16; flyer 3.128 mm on a
// 6.256 mm target at 148 m/s.
constexpr double rho_sic = 3215.0, E_sic = 449e9, nu_sic = 0.16, v_impact = 148.0;
constexpr double w_flyer = 3.128e-3, w_target = 6.256e-3;
// C_l = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) = 12195.2 m/s (physics-notes section 4).
const double cl_sic = std::sqrt(E_sic * (1 - nu_sic) / ((1 + nu_sic) * (1 - 2 * nu_sic) * rho_sic));
const double K_sic = E_sic / (3 * (1 - 2 * nu_sic)), G_sic = E_sic / (2 * (1 + nu_sic));
// The JH-1 card of table 7.1: K1 = 220 GPa, G = E / (2 (1 + nu)): C_l = 12194.0 m/s.
const double cl_jh1 = std::sqrt((220e9 + 4.0 / 3.0 * G_sic) / rho_sic);

/// JH-1 of table 7.1 with C = 0: the table has no rate term (the preset's C = 0.009 is from
/// Holmquist & Johnson 2002 and marked unconfirmed), and with C = 0 the spall problem has no
/// time scale of the material's, as the outside reference assumes.
material::JH1<material::Polynomial<double>> sic_jh1_rate_free() {
  const auto base = material::presets::sic_jh1();
  auto q = base.params();
  q.C = 0;
  return {base.eos(), q};
}

analysis::Lagrangian1dConfig plate(int target_zones, double end_time) {
  analysis::Lagrangian1dConfig cfg;
  cfg.velocity = v_impact, cfg.flyer_thickness = w_flyer, cfg.target_thickness = w_target;
  cfg.target_zones = target_zones, cfg.end_time = end_time;
  return cfg;
}

/// Arrival [s] at the free surface of wt of the compressive front of amplitude v/2 in a material
/// with p = K1 mu + K2 mu^2 (mu = rho/rho0 - 1) and a hypoelastic deviator (log strain): not
/// linear in the engineering strain eps = 1 - rho0/rho = u_p / C_l (6.1e-3 here), its front
/// moves at U = C_l (1 + eps/2 (K1 + K2 + 2G/3) / (K1 + 4G/3)) (sigma(eps) to second order,
/// U^2 = sigma / (rho0 eps)): 0.22% faster than C_l for the linear EOS, 0.45% for table 7.1's.
double front_arrival(double wt, double cl, double K1, double K2, double G) {
  const double eps = 0.5 * v_impact / cl;
  return wt / (cl * (1 + 0.5 * eps * (K1 + K2 + 2 * G / 3) / (K1 + 4 * G / 3)));
}

/// The time between the first rise through `level` and the next fall through it [s].
double pulse_duration(const std::vector<double>& t, const std::vector<double>& v, double level) {
  const double up = analysis::first_crossing(t, v, level);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k] > up && v[k - 1] >= level && v[k] < level)
      return t[k - 1] + (v[k - 1] - level) / (v[k - 1] - v[k]) * (t[k] - t[k - 1]) - up;
  return NAN;
}
}  // namespace

TEST_CASE("1D reference: bad parameters are rejected with their name, value and range",
          "[analysis]") {
  const auto sic = material::make_elastic(rho_sic, E_sic, nu_sic);
  auto cfg = plate(2, 1e-6);
  CHECK_THROWS_WITH(analysis::run_lagrangian_1d(sic, cfg),
                    Catch::Contains("target zones = 2") && Catch::Contains("[4, 1e7]"));
  cfg = plate(100, 1e-6);
  cfg.cfl = 1.5;
  CHECK_THROWS_WITH(analysis::run_lagrangian_1d(sic, cfg), Catch::Contains("cfl = 1.5"));
  cfg = plate(100, 1e-6);
  cfg.c_linear = -0.1;
  CHECK_THROWS_WITH(analysis::run_lagrangian_1d(sic, cfg),
                    Catch::Contains("linear viscosity c_linear = -0.1"));
  cfg = plate(100, 1e-6);
  cfg.target_thickness = 1e-3;
  CHECK_THROWS_AS(analysis::run_lagrangian_1d(sic, cfg), ParameterError);
  cfg = plate(100, 1e-6);
  cfg.gauge_depths = {7e-3};
  CHECK_THROWS_WITH(analysis::run_lagrangian_1d(sic, cfg), Catch::Contains("gauge depth = 0.007"));
}

TEST_CASE("Spall measures: pullback of a V-shaped signal, damage bands of a zone profile",
          "[analysis]") {
  // A free-surface history built by hand: 0 until t1 = 1 us, 100 m/s on the pulse (tau = 1 us),
  // a linear fall to 70 m/s at t1 + tau, a rise back to 90 m/s by t1 + 1.25 tau.
  std::vector<double> t, v;
  for (int k = 0; k <= 4000; ++k) {
    const double s = 1e-9 * k, u = (s - 1e-6) / 1e-6;  // pulse time in units of tau
    t.push_back(s);
    v.push_back(u < 0     ? 0
                : u < 0.8 ? 100
                : u < 1   ? 100 - 150 * (u - 0.8)
                          : std::min(90.0, 70 + 80 * (u - 1)));
  }
  const auto pb = analysis::find_pullback(t, v, 1e-6, 1e-6, 5.0);
  CHECK(pb.plateau == Approx(100.0));
  CHECK(pb.minimum == Approx(70.0));
  CHECK(pb.time_of_minimum == Approx(2e-6).margin(1e-9));
  CHECK(pb.recovered);
  CHECK(pb.pullback() == Approx(30.0));
  // Without the rise the minimum is the window's lowest value and no spall signal is seen.
  for (std::size_t k = 0; k < t.size(); ++k) v[k] = std::min(v[k], t[k] > 2e-6 ? 70.0 : v[k]);
  CHECK_FALSE(analysis::find_pullback(t, v, 1e-6, 1e-6, 5.0).recovered);
  // Ten zones of 1 mm, depths 9.5 ... 0.5 mm from the free surface: D = 1 at depths 4.5 and
  // 5.5 mm and again at 7.5 mm, D = 0.6 at 3.5 mm.
  analysis::Lagrangian1dResult r;
  r.zone_thickness = 1e-3;
  for (int j = 0; j < 10; ++j) {
    r.depth.push_back((9.5 - j) * 1e-3);
    r.damage.push_back(0.0);
  }
  r.damage[4] = r.damage[5] = r.damage[2] = 1.0, r.damage[6] = 0.6;
  const auto failed = analysis::damage_band(r, 1.0), half = analysis::damage_band(r, 0.5);
  CHECK(failed.zones == 3);
  CHECK(failed.width == Approx(3e-3));
  CHECK(failed.extent == Approx(4e-3));  // zones centred 4.5 to 7.5 mm: 4 to 8 mm
  CHECK(failed.centre == Approx((4.5 + 5.5 + 7.5) / 3 * 1e-3));
  CHECK(analysis::spall_plane(r) == Approx(failed.centre));
  CHECK(half.zones == 4);
  CHECK(half.extent == Approx(5e-3));
  CHECK(std::isnan(analysis::damage_band(r, 1.5).centre));
}

TEST_CASE("1D reference converges to the exact elastic pulse of a flyer plate", "[analysis]") {
  // Elastic SiC against ElasticPlateImpact: arrival wt / C_l, plateau = v (equal materials),
  // pulse 2w / C_l, then the target leaves the resting flyer and the pulse returns after
  // 2 wt / C_l: the window [0, 9w / C_l] holds the second pulse, so a contact that held in
  // tension (no separation) would show in the error.
  const auto sic = material::make_elastic(rho_sic, E_sic, nu_sic);
  const analysis::ElasticPlateImpact ex{v_impact, w_flyer, w_target, cl_sic};
  const double t1 = 9 * w_flyer / cl_sic;
  // Two viscosities: the default (c_quad 1.5, c_linear 0.06, the LS-DYNA bulk-viscosity pair)
  // and linear only (c_quad 0, c_linear 0.2). Linear elasticity has only linearly degenerate
  // waves: a front does not steepen, so it spreads under the linear term's diffusivity
  // nu = c_linear C_l dx to a width sqrt(nu t) ~ dx^(1/2), and the L1 error of a history of
  // jumps falls like dx^(1/2). Measured (100 / 200 / 400 / 800 zones): linear only 0.0353,
  // 0.0248, 0.0175, 0.0125 (orders 0.51, 0.50, 0.49); default 0.0252, 0.0162, 0.0108, 0.0074
  // (0.63, 0.59, 0.54: the quadratic term, which acts on the compressive fronts only and spreads
  // them like dx^(2/3), dominates at coarse zones, the linear one at fine).
  struct Viscosity {
    double c_quad, c_linear, order_lo, order_hi;
  };
  for (const Viscosity vis : {Viscosity{0.0, 0.2, 0.45, 0.55}, Viscosity{1.5, 0.06, 0.5, 0.7}}) {
    std::vector<double> l1;
    for (int n : {100, 200, 400, 800}) {
      auto cfg = plate(n, t1);
      cfg.c_quad = vis.c_quad, cfg.c_linear = vis.c_linear;
      const auto r = analysis::run_lagrangian_1d(sic, cfg);
      const double dx = w_target / n, err = analysis::l1_error(r.time, r.velocity, ex, 0.0, t1);
      l1.push_back(err);
      INFO("c_quad " << vis.c_quad << ", c_linear " << vis.c_linear << ", " << n << " zones: L1 "
                     << err);
      // Internal forces cancel node by node and the contact exchanges momentum: conserved to
      // round-off. The energy lost is the impact's: the two face nodes meet inelastically,
      // half a zone each, so the loss falls like dx (measured 0.44% / 0.22% / 0.11% / 0.05%).
      CHECK(std::abs(r.momentum - r.momentum0) < 1e-12 * std::abs(r.momentum0));
      CHECK(r.energy < r.energy0);
      CHECK(r.energy0 - r.energy < 0.5 * dx / w_flyer * r.energy0);
      // Arrival at half height: that of the finite-strain front (front_arrival: 1.1 ns before
      // wt / C_l; measured 0.9 ns before at 800 zones), within 1.5 zones' transit and 0.1% (the
      // third-order terms and the reflection at the free surface).
      const double arrival = analysis::first_crossing(r.time, r.velocity, 0.5 * v_impact);
      CHECK(std::abs(arrival - front_arrival(w_target, cl_sic, K_sic, 0, G_sic)) <
            1.5 * dx / cl_sic + 0.001 * ex.arrival());
      // Plateau (find_pullback's mean over the middle half of the pulse) = v, and the pulse
      // lasts 2w / C_l, both to the same resolution.
      const auto pb = analysis::find_pullback(r.time, r.velocity, ex.arrival(), ex.pulse_length(),
                                              0.05 * v_impact);
      CHECK(pb.plateau == Approx(v_impact).epsilon(0.005));
      CHECK(pulse_duration(r.time, r.velocity, 0.5 * v_impact) ==
            Approx(ex.pulse_length()).margin(2 * dx / cl_sic + 0.003 * ex.pulse_length()));
    }
    for (std::size_t k = 1; k < l1.size(); ++k) {
      const double order = std::log2(l1[k - 1] / l1[k]);
      INFO("c_quad " << vis.c_quad << ": order " << order << " between " << 50 * (1 << k) << " and "
                     << 100 * (1 << k) << " zones");
      CHECK(order > vis.order_lo);
      CHECK(order < vis.order_hi);
    }
    CHECK(l1.back() < 0.015);
  }
}

TEST_CASE("1D reference, JH-1 spall: a plane that narrows to the zone, the tension at the envelope",
          "[analysis]") {
  // Table 7.1 SiC (C = 0) at 148 m/s: the 2.9 GPa pulse is elastic (HEL 11.6 GPa); the release
  // waves meet w below the free surface (section 7.4), where the tension reaches JH-1's
  // uniaxial-strain limit and the material fails. 200 to 1,600 zones through the target (the
  // SPH's default spacing, 0.1955 mm, is 32): ~9 s in Release.
  const auto jh1 = sic_jh1_rate_free();
  // The material point's peak tension in uniaxial strain: the envelope's own number (0.903 GPa;
  // tests/material), which the spall plane must reach at every resolution.
  material::PathOptions<double> path;
  path.tension = true, path.strain_max = 0.01, path.strain_rate = 1e5, path.steps = 20000;
  double envelope = 0;
  for (const auto& s : material::drive(jh1, path)) envelope = std::max(envelope, s.stress_xx);
  REQUIRE(envelope == Approx(0.903e9).epsilon(0.01));
  const analysis::ElasticPlateImpact ex{v_impact, w_flyer, w_target, cl_jh1};
  const double dv_acoustic = 2 * envelope / (rho_sic * cl_jh1);  // 46.1 m/s
  std::vector<double> band1, band05;
  for (int n : {200, 400, 800, 1600}) {
    const double dx = w_target / n;
    const auto r = analysis::run_lagrangian_1d(jh1, plate(n, 1.6e-6));
    const auto pb = analysis::find_pullback(r.time, r.velocity, ex.arrival(), ex.pulse_length(),
                                            0.05 * v_impact);
    const auto failed = analysis::damage_band(r, 1.0), half = analysis::damage_band(r, 0.5);
    INFO(n << " zones: plateau " << pb.plateau << " m/s, pullback " << pb.pullback()
           << " m/s, plane " << failed.centre << " m, D = 1 band " << failed.width << " m ("
           << failed.zones << " zones), D >= 0.5 band " << half.width << " m, peak tension "
           << analysis::peak_tension(r) << " Pa");
    // Plateau and arrival as the elastic pulse's (the pulse stays elastic).
    CHECK(pb.plateau == Approx(v_impact).epsilon(0.005));
    // (the finite-strain front of the polynomial EOS, K2 = 361 GPa: 2.3 ns before wt / C_l;
    // measured 2.2 ns before at 1,600 zones).
    const double arrival = analysis::first_crossing(r.time, r.velocity, 0.5 * v_impact);
    CHECK(std::abs(arrival - front_arrival(w_target, cl_jh1, 220e9, 361e9, G_sic)) <
          1.5 * dx / cl_jh1 + 0.001 * ex.arrival());
    // The spall plane w below the free surface, within two zones (measured within half a
    // zone: 3.1436 / 3.1260 / 3.1336 / 3.1266 mm); one contiguous band.
    REQUIRE(failed.zones > 0);
    CHECK(std::abs(failed.centre - w_flyer) < 2 * dx);
    CHECK(failed.extent < failed.width + 4 * dx);
    // The peak tension is the envelope's, not more (measured 0.9027 / 0.9026 / 0.9025 /
    // 0.9025 GPa): the plane fails where the material point does.
    CHECK(analysis::peak_tension(r) == Approx(envelope).epsilon(0.01));
    // Pullback: a spall signal, below the undamped acoustic value 2 sigma / (rho0 C_l) = 46.1
    // m/s. JH-1 with C = 0 has no time scale: the notch in the release is as sharp as the
    // scheme lets it be and is filled by the same dissipation, so the pullback is the
    // dissipation's (measured 28.8 / 27.2 / 31.4 / 31.6 m/s; 36.2 at 800 zones with c_linear
    // 0.2, 17.8 with 0.02; bench/README.md "What sets the spall band"). Asserted: a
    // recovered signal between half and all of the acoustic value.
    CHECK(pb.recovered);
    CHECK(pb.pullback() < dv_acoustic);
    CHECK(pb.pullback() > 0.5 * dv_acoustic);
    band1.push_back(failed.width);
    band05.push_back(half.width);
  }
  // The failed band narrows in millimetres with each halving of the zone (measured 0.219,
  // 0.125, 0.070, 0.051 mm: 7, 8, 9, 13 zones; the D >= 0.5 band 0.250, 0.172, 0.117, 0.082
  // mm): the continuum's band shrinks toward a plane. 0.85 per halving (half of what the
  // measured ratios 0.57-0.72 take off), and the finest below a third of the coarsest.
  for (std::size_t k = 1; k < band1.size(); ++k) {
    CHECK(band1[k] < 0.85 * band1[k - 1]);
    CHECK(band05[k] < 0.85 * band05[k - 1]);
  }
  CHECK(band1.back() < band1.front() / 3);
}

TEST_CASE(
    "1D reference, Johnson-Cook steel: the elastic precursor at the HEL, then the plastic wave",
    "[analysis]") {
  // 42CrMo4 (the Taylor-bar set; linear EOS K = E / (3 (1 - 2 nu)), nu = 0.3; no damage
  // constants) with B = 0 and C = 0: perfectly plastic at Y0 = A = 806 MPa, so the precursor is
  // a plateau at the Hugoniot elastic limit of a J2 material in uniaxial strain,
  // sigma_HEL = (1 - nu) / (1 - 2 nu) Y0 = 1.4105 GPa (Meyers 1994, Dynamic Behavior of
  // Materials, section 7.2). A 5 mm flyer on a 10 mm target at 200 m/s (u_p = 100 m/s, past
  // the HEL's 30 m/s). Behind it the plastic wave travels at about the bulk speed sqrt(K / rho0).
  const auto base = material::presets::steel42crmo4_jc();
  auto q = base.params();
  q.B = 0, q.C = 0;
  const material::JohnsonCook<material::Linear<double>> steel(base.eos(), q);
  constexpr double E = 206.9e9, nu = 0.3, rho0 = 7830, Y0 = 806e6, v = 200;
  const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double cl = std::sqrt((K + 4 * G / 3) / rho0), cb = std::sqrt(K / rho0);
  const double sigma_hel = (1 - nu) / (1 - 2 * nu) * Y0;
  analysis::Lagrangian1dConfig cfg;
  cfg.velocity = v, cfg.flyer_thickness = 5e-3, cfg.target_thickness = 10e-3;
  cfg.target_zones = 400, cfg.end_time = 2.1e-6;
  const double depth = 5e-3;  // the gauge: mid-target
  cfg.gauge_depths = {depth};
  const auto r = analysis::run_lagrangian_1d(steel, cfg);
  const double L = cfg.target_thickness, x = L - depth, dx = L / cfg.target_zones;
  // The two states at finite strain, for the tight checks. The model measures the deviator in
  // the log strain and p = K mu, mu = rho/rho0 - 1: the elastic front ends where
  // ln(rho/rho0) = Y0 / (2G), and the plastic state lies on sigma(eps) = K eps / (1 - eps) +
  // 2 Y0 / 3 (eps = 1 - rho0/rho) where the Rayleigh line from the elastic state meets it
  // (Lagrangian jumps [sigma] = rho0 U [u], [eps] = [u] / U; u = v/2 by symmetry).
  const double ln_e = Y0 / (2 * G), eps_e = 1 - std::exp(-ln_e);
  const double sigma_e = K * std::expm1(ln_e) + 2 * Y0 / 3;  // 1.4127 GPa, +0.15%
  const double u_e = std::sqrt(sigma_e * eps_e / rho0);
  auto rayleigh = [&](double eps) {
    return K * eps / (1 - eps) + 2 * Y0 / 3 - sigma_e -
           rho0 * std::pow(0.5 * v - u_e, 2) / (eps - eps_e);
  };
  double lo = eps_e * 1.0001, hi = 0.1;  // rayleigh(lo) < 0 < rayleigh(hi)
  for (int it = 0; it < 200; ++it) (rayleigh(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const double eps_f = 0.5 * (lo + hi), sigma_f = K * eps_f / (1 - eps_f) + 2 * Y0 / 3;
  // Free surface between the elastic and the plastic arrivals: 2 sigma_HEL / (rho0 C_l)
  // (60.41 m/s) to 1% (the finite strain puts it 0.05% lower), and 2 u_e to 0.2% (measured
  // 60.41 against 60.38).
  const double t_el = L / cl, t_pl = L / cb;
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k)
    if (r.time[k] > t_el + 0.25 * (t_pl - t_el) && r.time[k] < t_el + 0.6 * (t_pl - t_el))
      sum += r.velocity[k], ++n;
  REQUIRE(n > 10);
  const double u_precursor = sum / n;
  INFO("precursor at the free surface " << u_precursor << " m/s");
  CHECK(u_precursor == Approx(2 * sigma_hel / (rho0 * cl)).epsilon(0.01));
  CHECK(u_precursor == Approx(2 * u_e).epsilon(0.002));
  // The gauge: -sigma_xx on the precursor's plateau is sigma_HEL (to 1%; the finite-strain
  // sigma_e to 0.5%: measured 1.4158 GPa, the plateau's slight rise toward the plastic front);
  // after the plastic wave the finite-strain state sigma_f = 4.0100 GPa to 0.2% (measured
  // 4.0098; the small-strain Rayleigh line sigma_HEL + rho0 C_b (v/2 - u_HEL) gives 3.975).
  const auto& g = r.gauges.front();
  const double t_gel = x / cl, t_gpl = x / cb;
  double hel_gauge = 0, final_gauge = 0, eps_p = 0;
  for (std::size_t k = 0; k < r.gauge_time.size(); ++k) {
    const double t = r.gauge_time[k];
    if (t > t_gel + 0.3 * (t_gpl - t_gel) && t < t_gel + 0.6 * (t_gpl - t_gel))
      hel_gauge = -g.sigma_xx[k];  // the last sample of the window
    if (t > t_gpl + 0.2e-6 && t < t_pl) final_gauge = -g.sigma_xx[k], eps_p = g.plastic_strain[k];
  }
  INFO("gauge: precursor " << hel_gauge << " Pa, plastic state " << final_gauge << " Pa");
  CHECK(hel_gauge == Approx(sigma_hel).epsilon(0.01));
  CHECK(hel_gauge == Approx(sigma_e).epsilon(0.005));
  CHECK(final_gauge == Approx(sigma_f).epsilon(0.002));
  // The plastic front reaches the gauge at x / U, U = [u] / [eps] = 4752 m/s (in reference
  // coordinates, from the impact): 1.0523 us, to 3 zones' transit (measured 1.0588 us, the
  // midpoint of a front a few zones wide); the stress crosses the middle of the two states then.
  const double t_front = x * (eps_f - eps_e) / (0.5 * v - u_e);
  const double mid = 0.5 * (sigma_e + sigma_f);
  std::vector<double> compression(g.sigma_xx.size());
  for (std::size_t k = 0; k < g.sigma_xx.size(); ++k) compression[k] = -g.sigma_xx[k];
  CHECK(analysis::first_crossing(r.gauge_time, compression, mid) ==
        Approx(t_front).margin(3 * dx / cb));
  // Plastic strain behind the plastic wave: in uniaxial strain the equivalent plastic strain is
  // 2/3 of the axial (log) strain beyond yield, 2/3 (-ln(1 - eps_f) - Y0 / (2G)) = 0.009918
  // (measured 0.009921).
  CHECK(eps_p == Approx(2.0 / 3.0 * (-std::log1p(-eps_f) - ln_e)).epsilon(0.002));
}
