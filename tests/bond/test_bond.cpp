// SPDX-License-Identifier: MIT
// Pseudo-spring bonds: rules, exactness with intact springs, a cut plate, bonded interfaces.
#include <catch2/catch.hpp>
#include <type_traits>

#include "flyer_plate/case.hpp"
#include "shatter/analysis/plate_impact.hpp"
#include "shatter/analysis/signal.hpp"
#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/bond/rules.hpp"
#include "shatter/contact/candidates.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/material/presets.hpp"
#include "shatter/material/strength/jh1.hpp"
#include "shatter/neighbour/brute_force.hpp"
#include "shatter/neighbour/concepts.hpp"
#include "shatter/observe/energies.hpp"
#include "shatter/observe/probes.hpp"
#include "shatter/solver/simulation.hpp"
#include "shatter/sph/pair_rates.hpp"

using namespace shatter;

namespace {
struct Springs2 : SchemeDefaults<2> {
  using Bonds = bond::PseudoSpring<bond::MeanDamage>;
};
struct Springs1 : SchemeDefaults<1> {
  using Bonds = bond::PseudoSpring<bond::MeanDamage>;
};
struct Plain2 : SchemeDefaults<2> {};
const auto sic = material::make_elastic(3215.0, 449e9, 0.16);
const auto alu = material::make_elastic(2700.0, 70e9, 0.33);

}  // namespace

TEST_CASE("Bond rules: mean damage and binary, symmetric, irreversible, threshold", "[bond]") {
  const bond::MeanDamage mean;  // threshold 1: breaks when both particles have failed
  CHECK(mean.factor(1.0f, 0.0, 0.0) == 1.0f);
  CHECK(mean.factor(1.0f, 0.2, 0.6) == Approx(0.6f));  // f = 1 - (0.2 + 0.6)/2
  CHECK(mean.factor(1.0f, 0.6, 0.2) == mean.factor(1.0f, 0.2, 0.6));
  CHECK(mean.factor(1.0f, 1.0, 0.0) == Approx(0.5f));
  CHECK(mean.factor(1.0f, 1.0, 1.0) == 0.0f);
  CHECK(mean.factor(0.3f, 0.0, 0.0) == 0.3f);  // never heals
  const bond::MeanDamage early(0.5);
  CHECK(early.factor(1.0f, 1.0, 0.0) == 0.0f);  // spring damage 0.5 reaches the threshold
  const bond::Binary binary(0.5);
  CHECK(binary.factor(1.0f, 0.4, 0.5) == 1.0f);
  CHECK(binary.factor(1.0f, 0.5, 0.5) == 0.0f);
  CHECK(binary.factor(0.0f, 0.0, 0.0) == 0.0f);
  CHECK_THROWS_AS(bond::MeanDamage(0.0), ParameterError);
  CHECK_THROWS_AS(bond::Binary(1.5), ParameterError);
}

TEST_CASE("16-bit spring factors: exact round trip, no rounding to broken, monotone", "[bond]") {
  using F = sph::PairFactor;
  std::size_t bad = 0;
  for (unsigned q = 0; q <= F::one; ++q) bad += F::pack(F::value(F::Stored(q))) != q;
  CHECK(bad == 0);  // re-packing an unchanged factor never moves it
  CHECK(F::value(F::one) == 1.0f);
  CHECK(F::pack(0.0f) == 0);
  CHECK(F::pack(-0.1f) == 0);
  CHECK(F::pack(1e-9f) == 1);  // tiny but intact: only a rule breaks a spring
  CHECK(F::pack(2.0f) == F::one);
  CHECK(std::abs(F::value(F::pack(0.3f)) - 0.3f) <= 0.5f / 65535.0f);
  for (float f = 0.0f; f < 1.0f; f += 0.001f) CHECK(F::pack(f) <= F::pack(f + 0.001f));
}

TEST_CASE("With every f_ij = 1, corrected sums reproduce linear fields exactly", "[bond]") {
  // Immediate-neighbour connectivity of a 2D lattice moved by up to 20% of a spacing.
  Particles<2> ps;
  const auto pts = scene::lattice(scene::Box<2>{Vec<2>(0, 0), Vec<2>(8e-3, 6e-3)}, 1e-3);
  ps.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ps.x[i] = pts[i];
    ps.m[i] = 1e-3;
    ps.rho[i] = 1000;
    ps.h[i] = 1.2e-3;
  }
  neighbour::PairList pl;
  neighbour::BruteForce<2>{}.find(std::span<const Vec<2>>(ps.x), 1.5e-3, pl,
                                  neighbour::detail::AcceptAll{});
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.x[i] += 2e-4 * Vec<2>(std::sin(7.0 * i), std::cos(3.0 * i));
  Mat<2> A;
  A << 0.3, -1.2, 0.8, 0.5;
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = A * ps.x[i] + Vec<2>(1, 2);
  const std::vector<sph::PairFactor::Stored> ones(pl.entries(), sph::PairFactor::one);
  std::vector<SymMat<2>> C;
  std::vector<Mat<2>> L;
  sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::RandlesLibersky{}, C, L,
                                                  sph::EntryWeights{ones.data()});
  for (const auto& g : L) CHECK((g - A).cwiseAbs().maxCoeff() < 1e-11);
  // f = 1 everywhere is the same computation as no springs at all, bit for bit.
  std::vector<SymMat<2>> C0;
  std::vector<Mat<2>> L0;
  sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::RandlesLibersky{}, C0, L0);
  for (std::size_t i = 0; i < ps.size(); ++i) CHECK(L0[i] == L[i]);
}

TEST_CASE("A plate cut by breaking every spring across a plane separates freely", "[bond]") {
  // The halves move apart at +-10 m/s. Intact, the plate is stretched and tension waves load
  // every particle; cut along x = 0, each half moves rigidly: no force crosses the cut, each
  // half keeps its own momentum, and the gap opens at 20 m/s.
  const double dp = 2e-4, L = 2e-3, v = 10.0, t_end = 0.3e-6;
  auto setup = [&](Simulation<Springs2>& sim) {
    auto b = scene::box_body<2>("plate", Vec<2>(-L, 0), Vec<2>(L, L), dp, Vec<2>::Zero());
    sim.add_body(b, sic);
    sim.initialise();
    auto& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i][0] = ps.x[i][0] < 0 ? -v : v;
  };
  Simulation<Springs2> cut;
  setup(cut);
  const std::size_t broken =
      cut.break_springs([](const Vec<2>& a, const Vec<2>& b) { return (a[0] < 0) != (b[0] < 0); });
  // 10 rows: one normal and two diagonal springs per row cross, minus the two edge diagonals.
  CHECK(broken == 10 + 2 * 9);
  CHECK(cut.broken_springs() == broken);
  observe::EnergyTally<2> tally(1);
  cut.run(t_end, tally);
  const auto& ps = cut.particles();
  double left = 0, right = 0, amax = 0, left_face = -1, right_face = 1;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    (ps.x[i][0] < 0 ? left : right) += ps.m[i] * ps.v[i][0];
    amax = std::max(amax, ps.a[i].norm());
    if (ps.x[i][0] < 0)
      left_face = std::max(left_face, ps.x[i][0]);
    else
      right_face = std::min(right_face, ps.x[i][0]);
  }
  const double half_momentum = 0.5 * ps.size() * ps.m[0] * v;
  CHECK(left == Approx(-half_momentum).epsilon(1e-12));
  CHECK(right == Approx(half_momentum).epsilon(1e-12));
  CHECK(amax < 1e-6);  // [m/s^2]; rigid motion: zero up to round-off of the stress-free sums
  CHECK(right_face - left_face == Approx(dp + 2 * v * t_end).epsilon(1e-9));
  for (const auto& p : tally.momentum()) CHECK(std::abs(p[0]) < 1e-12 * half_momentum);

  Simulation<Springs2> intact;  // the same without the cut: the halves pull on each other
  setup(intact);
  intact.run(t_end);
  double amax_intact = 0;
  for (const auto& a : intact.particles().a) amax_intact = std::max(amax_intact, a.norm());
  CHECK(amax_intact > 1e6);
}

TEST_CASE("Fragments whose springs broke meet through contact and do not pass through", "[bond]") {
  const double dp = 2e-4, L = 2e-3, v = 20.0;
  Simulation<Springs2> sim;
  sim.add_body(scene::box_body<2>("plate", Vec<2>(-L, 0), Vec<2>(L, L), dp, Vec<2>::Zero()), sic);
  sim.initialise();
  sim.break_springs([](const Vec<2>& a, const Vec<2>& b) { return (a[0] < 0) != (b[0] < 0); });
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i][0] = ps.x[i][0] < 0 ? v : -v;  // closing
  double min_gap = 1;
  struct Gap {
    double* g;
    void on_step(const Simulation<Springs2>& s) {
      const auto& p = s.particles();
      double l = -1, r = 1;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.id[i] % 20 < 10)
          l = std::max(l, p.x[i][0]);  // ids: row-major, 20 per row
        else
          r = std::min(r, p.x[i][0]);
      }
      *g = std::min(*g, r - l);
    }
  } gap{&min_gap};
  const double cl = 12195;
  sim.run(4 * L / cl, gap);
  // Contact closes the gap by at most sigma/(kappa M) of a spacing (PenaltyContact): the impact
  // stress rho c v = 0.78 GPa against M = 478 GPa is 0.2%; allow 5%.
  CHECK(min_gap > 0.95 * dp);
  CHECK(min_gap < 0.999 * dp);  // ... and they did touch
}

namespace {
struct Jh1Springs2 : SchemeDefaults<2> {
  using Bonds = bond::PseudoSpring<bond::MeanDamage>;
  using Materials = material::Set<material::JH1<material::Polynomial<double>>>;
};
}  // namespace

TEST_CASE("Contact pairs added after broken springs: merged once into sorted rows, checked on read",
          "[bond]") {
  contact::Candidates<double> c;
  Particles<2, double> ps;
  ps.resize(4);
  for (std::size_t i = 0; i < 4; ++i) ps.x[i] = Vec<2>(double(i), 0.0);
  neighbour::BruteForce<2, double> search;
  // A first search (stale at the start) within 1.5 of 1: pairs of neighbours only.
  c.update(search, false, 0.0, ps, 1.0, 0.5, 0.0,
           [](std::uint32_t, std::uint32_t) { return true; });
  REQUIRE(c.pairs.index == std::vector<std::uint32_t>{1, 0, 2, 1, 3, 2});
  c.add(0, 3);
  c.add(0, 3);  // twice: one entry
  c.add(1, 2);  // a candidate already
  c.add(3, 0);
  CHECK(c.added_fit(4, 4));
  CHECK_FALSE(c.added_fit(3, 4));  // row 3 beyond the rows
  CHECK_FALSE(c.added_fit(4, 3));  // particle 3 beyond the particles
  // No displacement: no search, the added pairs are merged into their rows, ascending.
  CHECK_FALSE(c.update(search, false, 0.0, ps, 1.0, 0.5, 0.0,
                       [](std::uint32_t, std::uint32_t) { return true; }));
  CHECK(c.pairs.index == std::vector<std::uint32_t>{1, 3, 0, 2, 1, 3, 0, 2});
  CHECK(c.pairs.offset == std::vector<std::uint32_t>{0, 2, 4, 6, 8});
  CHECK(c.added_fit(0, 0));  // nothing pending
  c.add(2, 0);
  c.invalidate();  // a search will find them: dropped
  CHECK(c.added_fit(0, 0));
}

TEST_CASE("Springs that end mid-run become contact pairs at once: the run of a search every step",
          "[bond]") {
  // A SiC flyer at 600 m/s on a SiC block (JH-1, table 7.1), springs broken outright when
  // the rule gives 0 (no failed pairs): broken pairs under compression are in contact at once.
  // They join the candidates without a search (contact::Candidates::add); with skin 0 every step
  // searches. The penalty acts below one spacing and the rows stay sorted, so both runs agree
  // bit for bit, and the first does far fewer searches.
  auto run = [](double skin) {
    Simulation<Jh1Springs2> sim;
    sim.contact.skin = skin;
    sim.bonds.failed_pairs = false;
    const double dp = 2e-4;
    const auto jh1 = material::presets::sic_jh1();
    sim.add_body(scene::box_body<2>("block", Vec<2>(0, 0), Vec<2>(4e-3, 3e-3), dp), jh1);
    sim.add_body(scene::box_body<2>("flyer", Vec<2>(1e-3, 3e-3), Vec<2>(3e-3, 4e-3), dp,
                                    Vec<2>(0.0, -600.0)),
                 jh1);
    sim.initialise();
    for (int k = 0; k < 150; ++k) sim.step();
    return sim;
  };
  const auto skin = run(0.5);
  const auto every = run(0.0);
  INFO("broken springs " << skin.broken_springs() << ", searches " << skin.contact_searches()
                         << " against " << every.contact_searches());
  CHECK(skin.broken_springs() > 100);
  CHECK(skin.contact_searches() * 4 < every.contact_searches());
  CHECK(skin.particles().x == every.particles().x);
  CHECK(skin.particles().v == every.particles().v);
  CHECK(skin.contact_energy() == every.contact_energy());
}

TEST_CASE(
    "A bonded bilayer: the interface fails at the weaker strength in tension and "
    "transmits compression as one continuum",
    "[bond]") {
  // 1D: SiC on x < 0, aluminium on x > 0, bonded, under a uniform strain rate v = rate * x
  // (continuous at the interface, so no start-up shock). Far from the interface the stresses
  // grow as M_k rate t (M = rho C_l^2); at the interface the acoustic correction waves give
  // sigma* = (Z2 M1 + Z1 M2)/(Z1 + Z2) rate t (Z = rho C_l; velocity continuity and traction
  // balance of the two half-spaces, Meyers 1994 ch. 3), until the release from the free ends
  // arrives (after L / C_l of the SiC, 0.41 us here).
  const double dp = 1e-4, L = 5e-3, rate = 2000.0;  // [1/s]
  const double c1 = material::longitudinal_speed(sic), c2 = material::longitudinal_speed(alu);
  const double z1 = 3215 * c1, z2 = 2700 * c2, M1 = z1 * c1, M2 = z2 * c2;
  const double M_eff = (z2 * M1 + z1 * M2) / (z1 + z2);
  // Weaker material's tensile strength: aluminium 120 MPa against SiC's 750 MPa (JH-1 T).
  const double strength = std::min(120e6, 750e6);
  const double t_break = strength / (M_eff * rate);  // 0.28 us, before the end releases
  // The transmitted stress is probed in the aluminium at x_p = 1 mm (10 spacings from the
  // interface) at t_p = 0.8 t_break: sigma(x_p, t_p) = M2 rate t_p + (M_eff - M2) rate (t_p -
  // x_p / C2), the far field plus the correction wave launched at the interface.
  const double x_p = 1e-3, t_p = 0.8 * t_break;
  const double sigma_p = (M2 * t_p + (M_eff - M2) * (t_p - x_p / c2)) * rate;
  struct Watch {
    double x_p, t_p, t_first_break = -1, probe = 0;
    void on_step(const Simulation<Springs1>& s) {
      const auto& p = s.particles();
      if (t_first_break < 0 && s.broken_springs() > 0) t_first_break = double(s.time());
      if (probe != 0 || s.time() < t_p) return;
      std::size_t best = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (std::abs(p.x[i][0] - x_p) < std::abs(p.x[best][0] - x_p)) best = i;
      probe = p.stress(best)(0, 0);
    }
  };
  auto run = [&](double sign, double t_end, Watch& w) {
    Simulation<Springs1> sim;
    sim.add_body(scene::box_body<1>("sic", Vec<1>(-L), Vec<1>(0.0), dp, Vec<1>(0.0)), sic);
    sim.add_body(scene::box_body<1>("al", Vec<1>(0.0), Vec<1>(L), dp, Vec<1>(0.0)), alu);
    sim.bond_bodies(0, 1, strength);
    sim.initialise();
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      sim.particles().v[i][0] = sign * rate * sim.particles().x[i][0];
    sim.run(t_end, w);
    return sim.contact_energy();
  };
  {  // pulled apart: the interface springs break when sigma* reaches the strength
    Watch w{x_p, t_p};
    run(1.0, 2 * t_break, w);
    REQUIRE(w.t_first_break > 0);
    // 10%: the interface pair sits half a spacing either side of the interface, inside the
    // correction zone that the kernel smooths over ~2h; the break time tracks sigma* closely.
    CHECK(w.t_first_break == Approx(t_break).epsilon(0.10));
    CHECK(w.probe == Approx(sigma_p).epsilon(0.10));  // the bond transmits the tension
  }
  {  // pushed together as hard: compression crosses the bonded pairs, nothing breaks
    Watch w{x_p, t_p};
    const double contact = run(-1.0, t_break, w);
    CHECK(w.t_first_break < 0);
    CHECK(contact == 0.0);  // the bonded pairs are no contact pairs (bond::CohesiveLaw)
    CHECK(-w.probe == Approx(sigma_p).epsilon(0.10));
  }
}

TEST_CASE("The cohesive law of an interface spring: onset, linear softening, mixed mode",
          "[bond]") {
  // One SiC-Al pair across a horizontal interface (body 0 below, body 1 above), its stresses
  // set by hand (bond::CohesiveLaw, Camacho & Ortiz 1996): bonded below the effective traction
  // sqrt(<t_n>^2 + (t_s / beta)^2) = sigma_c, then f = 1 - delta / delta_c with
  // delta = sqrt(<delta_n>^2 + beta^2 delta_s^2) the opening since onset, broken for good at
  // delta_c = 2 G_c / sigma_c.
  const double s = 1e-4, sigma_c = 300e6, tau_c = 150e6, G_c = 30.0;
  const double beta = tau_c / sigma_c, delta_c = 2 * G_c / sigma_c;  // 2e-7 m
  const bond::CohesiveLaw law{sigma_c, tau_c, G_c};
  REQUIRE(law.critical_opening() == Approx(delta_c));
  using F = sph::PairFactor;
  Particles<2> ps;
  neighbour::PairList pl;
  bond::SpringState<double> sp;
  std::vector<std::uint32_t> rows;
  const std::vector<float> intact{0.0f, 0.0f};
  auto reset_with = [&](const bond::CohesiveLaw& with) {
    ps = Particles<2>{};
    ps.resize(2);
    ps.x[0] = Vec<2>(0, 0);
    ps.x[1] = Vec<2>(0, s);
    ps.body[1] = 1;
    pl.offset = {0, 1, 2};
    pl.index = {1, 0};
    bond::init_springs(ps, pl, {bond::Interface{0, 1, with}}, sp, rows);
    REQUIRE(sp.iface_entry.size() == 2);
  };
  auto reset = [&] { reset_with(law); };
  auto load = [&](double syy, double sxy) {  // the same stress at both particles
    for (int i = 0; i < 2; ++i) {
      ps.p[i] = 0;
      ps.S[i] = {};
      ps.S[i].c[1] = syy;
      ps.S[i].c[3] = sxy;
    }
    return bond::update_interfaces(ps, pl, rows, intact, sp);
  };
  auto factor = [&] {
    REQUIRE(sp.f[0] == sp.f[1]);  // both ends agree, bit for bit
    return F::value(sp.f[0]);
  };
  auto status = [&] { return sp.iface_status[0]; };
  SECTION("tension: onset at sigma_c, then linear in the opening, irreversible") {
    reset();
    REQUIRE(sp.iface_mate[0] == 1);
    load(0.99 * sigma_c, 0);
    CHECK(status() == bond::InterfaceStatus::bonded);
    CHECK(factor() == 1.0);
    load(-50 * sigma_c, 0.9 * tau_c);  // compression never starts it; shear below tau_c
    CHECK(status() == bond::InterfaceStatus::bonded);
    load(1.01 * sigma_c, 0);
    CHECK(status() == bond::InterfaceStatus::softening);
    CHECK(factor() == 1.0);  // no opening yet
    ps.x[1][1] = s + 0.25 * delta_c;
    load(sigma_c, 0);
    CHECK(factor() == Approx(0.75).margin(1e-4));  // 16-bit factor
    ps.x[1][1] = s;                                // closing does not heal it
    load(sigma_c, 0);
    CHECK(factor() == Approx(0.75).margin(1e-4));
    ps.x[1][1] = s + 0.6 * delta_c;
    load(0, 0);  // the opening, not the stress, drives the softening
    CHECK(factor() == Approx(0.4).margin(1e-4));
    ps.x[1][1] = s + 1.01 * delta_c;
    CHECK(load(0, 0) == 2);  // broken, from both ends
    CHECK(status() == bond::InterfaceStatus::broken);
    CHECK(sp.f[0] == 0);
    CHECK(sp.broken() == 1);
    ps.x[1][1] = s;
    load(0, 0);
    CHECK(sp.f[0] == 0);  // for good
  }
  SECTION("shear: onset at tau_c, softening with beta times the slip") {
    reset();
    load(0, 0.99 * tau_c);
    CHECK(status() == bond::InterfaceStatus::bonded);
    load(0, -1.01 * tau_c);  // either sense
    CHECK(status() == bond::InterfaceStatus::softening);
    ps.x[1][0] = 0.5 * delta_c / beta;  // slip: effective opening beta * 0.5 delta_c / beta
    load(0, 0);
    CHECK(factor() == Approx(0.5).margin(1e-4));
  }
  SECTION("compression raises the shear strength by friction") {
    bond::CohesiveLaw rough = law;
    rough.friction = 0.4;  // onset at |t_s| = tau_c + 0.4 |t_n| under compression t_n < 0
    reset_with(rough);
    load(-2 * sigma_c, tau_c + 0.4 * 2 * sigma_c * 0.98);
    CHECK(status() == bond::InterfaceStatus::bonded);
    load(-2 * sigma_c, tau_c + 0.4 * 2 * sigma_c * 1.02);
    CHECK(status() == bond::InterfaceStatus::softening);
  }
  SECTION("mixed mode: the quadratic onset criterion") {
    reset();
    load(0.6 * sigma_c, 0.6 * tau_c);  // sqrt(0.72) = 0.85 < 1
    CHECK(status() == bond::InterfaceStatus::bonded);
    load(0.75 * sigma_c, 0.75 * tau_c);  // sqrt(1.125) = 1.06 > 1
    CHECK(status() == bond::InterfaceStatus::softening);
  }
  SECTION("no fracture energy: breaks at onset; a failed particle breaks it") {
    reset();
    sp.iface_opening.assign(2, 0.0f);
    CHECK(load(1.01 * sigma_c, 0) == 2);
    CHECK(status() == bond::InterfaceStatus::broken);
    reset();
    CHECK(bond::update_interfaces(ps, pl, rows, std::vector<float>{0.0f, 1.0f}, sp) == 2);
  }
}

TEST_CASE("A bonded interface transmits shear up to its shear strength, then slides", "[bond]") {
  // 2D: SiC below (y < 0), aluminium above, bonded with tau_c = 100 MPa and no fracture energy,
  // under simple shear v_x = rate * y (continuous across the interface). The shear stress at
  // the interface grows as tau* = (Z2 G1 + Z1 G2)/(Z1 + Z2) rate t with the shear impedances
  // Z = rho C_s (the shear form of the 1D correction-wave result above), until the releases
  // from the free faces arrive: 6 mm of SiC at C_s 7.7 km/s and 2.5 mm of aluminium at
  // 3.1 km/s, 0.77 and 0.8 us; the gauge springs are within 1 mm of the axis, 6 mm from the
  // free sides (0.77 us), and the run ends at 0.64 us.
  const double dp = 1e-4, rate = 5e3;  // [1/s]
  const double g1 = 449e9 / (2 * 1.16), g2 = 70e9 / (2 * 1.33);
  const double z1 = std::sqrt(3215 * g1), z2 = std::sqrt(2700 * g2);
  const double tau_rate = (z2 * g1 + z1 * g2) / (z1 + z2) * rate;  // [Pa/s]
  const double tau_c = 100e6, t_break = tau_c / tau_rate;          // 0.29 us
  Simulation<Springs2> sim;
  sim.add_body(scene::box_body<2>("sic", Vec<2>(-7e-3, -6e-3), Vec<2>(7e-3, 0), dp), sic);
  sim.add_body(scene::box_body<2>("al", Vec<2>(-7e-3, 0), Vec<2>(7e-3, 2.5e-3), dp), alu);
  sim.bond_bodies(0, 1, bond::CohesiveLaw{10 * tau_c, tau_c, 0.0, 0.0});
  sim.initialise();
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    sim.particles().v[i][0] = rate * sim.particles().x[i][1];
  struct Watch {
    double t_p, t_first = -1, probe = 0, after = 0, span = 0, ring1 = 0, ring2 = 0, t_last = 0;
    void on_step(const Simulation<Springs2>& s) {
      const auto& st = s.state();
      const auto& p = s.particles();
      for (std::size_t q = 0; q < st.springs.iface_entry.size() && t_first < 0; ++q) {
        const auto i = st.entry_row[st.springs.iface_entry[q]];
        if (std::abs(p.x[i][0]) < 1e-3 &&
            st.springs.iface_status[q] == bond::InterfaceStatus::broken)
          t_first = double(s.time());
      }
      // Mean shear stress of the first aluminium row within 1 mm of the axis.
      double sum = 0;
      int n = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.body[i] == 1 && p.x[i][1] < 1e-4 && std::abs(p.x[i][0]) < 1e-3)
          sum += p.stress(i)(0, 1), ++n;
      if (probe == 0 && s.time() >= t_p) probe = sum / n;
      const double t = double(s.time());
      if (t_first > 0 && t < t_first + 0.3e-6) {  // after the break: mean, and the ringing
        after += sum / n * (t - t_last), span += t - t_last;
        auto& peak = t < t_first + 0.15e-6 ? ring1 : ring2;
        peak = std::max(peak, std::abs(sum / n));
      }
      t_last = t;
    }
  } w{0.8 * t_break};
  sim.run(t_break + 0.35e-6, w);
  REQUIRE(w.t_first > 0);
  // 10%, as the tensile test: the gauge pairs straddle the interface inside the kernel's
  // smoothing zone; the stress there tracks tau* closely.
  CHECK(w.t_first == Approx(t_break).epsilon(0.10));
  // Transmitted up to the strength: the first aluminium row (y_p = dp / 2) at t_p = 0.8 t_break
  // holds the far field plus the correction wave from the interface, G2 rate t_p +
  // (tau_rate - G2 rate)(t_p - y_p / C_s2) = 76.6 MPa (measured 72.9).
  const double t_p = 0.8 * t_break, y_p = 0.5 * dp, c2 = std::sqrt(g2 / 2700);
  CHECK(w.probe ==
        Approx(g2 * rate * t_p + (tau_rate - g2 * rate) * (t_p - y_p / c2)).epsilon(0.10));
  // Once broken the frictionless interface carries no shear: the first row unloads (the
  // continuum value there is G2 rate y / C_s = 2 MPa) and rings about zero, the ringing
  // decaying: its mean over 0.3 us after the break is below 10% of tau_c (measured 5%),
  // and the second 0.15 us rings less than half as much as the first (36 against 95 MPa).
  w.after /= w.span;
  CHECK(std::abs(w.after) < 0.1 * tau_c);
  CHECK(w.ring2 < 0.5 * w.ring1);
}

TEST_CASE("Interface forces are continuous through the rest distance (no chatter)", "[bond]") {
  // 1D: SiC and aluminium bars bonded, the aluminium moved rigidly away from the SiC and then
  // back through the rest distance into compression at 0.5 m/s, the SiC held at rest (the
  // velocities are prescribed after every step). The force on the SiC's interface particle,
  // m a, follows the interface stress, which grows linearly with the relative displacement:
  // a smooth curve with one kink at the reversal. A pair whose interaction switched at the
  // rest distance (compression handed to contact) would jump there: the largest step-to-step
  // change of the force may be at most 3 times the median one.
  const double dp = 1e-4, u = 0.5;
  Simulation<Springs1> sim;
  sim.add_body(scene::box_body<1>("sic", Vec<1>(-1e-3), Vec<1>(0.0), dp, Vec<1>(0.0)), sic);
  sim.add_body(scene::box_body<1>("al", Vec<1>(0.0), Vec<1>(1e-3), dp, Vec<1>(0.0)), alu);
  sim.bond_bodies(0, 1, 1e12);
  sim.initialise();
  auto& ps = sim.particles();
  std::size_t probe = 0;  // the SiC particle next to the interface
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.body[i] == 0 && ps.x[i][0] > ps.x[probe][0]) probe = i;
  const std::size_t n = 200;
  std::vector<double> force;
  double gap_min = 1, gap_max = -1;
  for (std::size_t k = 0; k < 3 * n / 2; ++k) {
    // Away and back through the rest distance, the velocity continuous (the viscosity of the
    // pair follows the velocity): u cos(pi k / n), the displacement a sine.
    const double v = u * std::cos(M_PI * double(k) / double(n));
    for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i][0] = ps.body[i] == 1 ? v : 0.0;
    sim.step();
    force.push_back(ps.m[probe] * ps.a[probe][0]);
    double al = 1;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.body[i] == 1) al = std::min(al, ps.x[i][0]);
    gap_min = std::min(gap_min, al - 0.5 * dp);
    gap_max = std::max(gap_max, al - 0.5 * dp);
  }
  REQUIRE(gap_max > 0);  // it was pulled open ...
  REQUIRE(gap_min < 0);  // ... and pushed through the rest distance
  CHECK(sim.broken_springs() == 0);
  std::vector<double> jumps;
  for (std::size_t k = 1; k < force.size(); ++k) jumps.push_back(std::abs(force[k] - force[k - 1]));
  std::vector<double> sorted = jumps;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2], largest = sorted.back();
  INFO("median " << median << " N, largest " << largest << " N at step "
                 << std::max_element(jumps.begin(), jumps.end()) - jumps.begin());
  REQUIRE(median > 0);
  CHECK(largest < 3 * median);
}

TEST_CASE("Failed springs carry the pair while closed, open on stretch, separate for good",
          "[bond]") {
  // Two failed particles (D = 1) joined by a spring of rest length s (bond::PseudoSpring):
  // closed (r <= r0) -> f = 1, open -> f = 0, closed again -> f = 1, and past
  // r0 (1 + separation_strain) separated for good (then contact is their only interaction).
  const double s = 1e-3;
  Particles<2> ps;
  ps.resize(2);
  ps.x[0] = Vec<2>(0, 0);
  ps.x[1] = Vec<2>(s, 0);
  neighbour::PairList pl;
  pl.offset = {0, 1, 2};
  pl.index = {1, 0};
  bond::SpringState<double> sp;
  std::vector<std::uint32_t> rows;
  bond::init_springs(ps, pl, {}, sp, rows);
  REQUIRE(sp.r0[0] == Approx(s));
  const std::vector<float> failed{1.0f, 1.0f};
  bond::PseudoSpring<bond::MeanDamage> bonds;
  using F = sph::PairFactor;
  auto at = [&](double r) {
    ps.x[1] = Vec<2>(r, 0);
    return bond::update_springs(bonds, ps, pl, failed, sp);
  };
  CHECK(at(0.98 * s) == 0);  // compressed: the rule broke it, but it carries the pair in full
  CHECK(sp.status[0] == bond::SpringStatus::failed);
  CHECK(sp.f[0] == F::one);
  CHECK(sp.f[1] == F::one);  // both rows agree
  CHECK(at(1.01 * s) == 0);  // opening: no interaction, not yet separated
  CHECK(sp.f[0] == 0);
  CHECK(sp.broken() == 0);
  CHECK(sp.failed() == 1);
  CHECK(at(0.99 * s) == 0);  // closed again: restored
  CHECK(sp.f[0] == F::one);
  CHECK(at(1.6 * s) == 2);  // past r0 (1 + 0.5): separated, from both rows
  CHECK(sp.status[0] == bond::SpringStatus::separated);
  CHECK(sp.broken() == 1);
  CHECK(at(0.9 * s) == 0);  // for good
  CHECK(sp.f[0] == 0);
  // Without failed pairs the same spring ends the interaction on D = 1, closed or not.
  bond::init_springs(ps, pl, {}, sp, rows);
  bonds.failed_pairs = false;
  CHECK(at(0.98 * s) == 2);
  CHECK(sp.f[0] == 0);
  CHECK(sp.status[0] == bond::SpringStatus::intact);
  CHECK(sp.broken() == 1);
  // A spring of one failed and one intact particle keeps the mean-damage factor 1/2.
  bond::init_springs(ps, pl, {}, sp, rows);
  bonds.failed_pairs = true;
  bond::update_springs(bonds, ps, pl, std::vector<float>{1.0f, 0.0f}, sp);
  CHECK(F::value(sp.f[0]) == Approx(0.5).margin(1e-4));
  CHECK(sp.status[0] == bond::SpringStatus::intact);
}

TEST_CASE("A failed spring is no contact pair until it separates", "[bond]") {
  // Contact candidates are the pairs the SPH sums do not carry: a failed spring still carries
  // its pair whenever it closes, so the penalty must not act on it as well.
  Simulation<Springs2> sim;
  sim.add_body(scene::box_body<2>("a", Vec<2>(0, 0), Vec<2>(2e-3, 1e-3), 5e-4, Vec<2>(0, 0)), sic);
  sim.initialise();
  auto& st = sim.state();
  st.springs.status.assign(st.springs.status.size(), bond::SpringStatus::failed);
  std::fill(st.springs.f.begin(), st.springs.f.end(), std::uint16_t(0));  // all open
  const std::uint32_t j = st.pairs.index[st.pairs.begin(0)];
  CHECK(solver::connected(st, 0, j));
  st.springs.status[st.pairs.begin(0)] = bond::SpringStatus::separated;
  CHECK_FALSE(solver::connected(st, 0, j));
}
