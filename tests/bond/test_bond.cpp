// SPDX-License-Identifier: MIT
// Pseudo-spring bonds: rules, exactness with intact springs, a cut plate, bonded interfaces.
#include <catch2/catch.hpp>
#include <type_traits>

#include "flyer_plate/case.hpp"
#include "shatter/analysis/plate_impact.hpp"
#include "shatter/analysis/signal.hpp"
#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/bond/rules.hpp"
#include "shatter/kernel/wendland_c2.hpp"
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

TEST_CASE(
    "A bonded bilayer: the interface fails at the weaker strength in tension and "
    "transmits compression",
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
  {  // pushed together as hard: compression crosses through contact, nothing breaks
    Watch w{x_p, t_p};
    const double contact = run(-1.0, t_break, w);
    CHECK(w.t_first_break < 0);
    CHECK(contact > 0.0);  // the interface is carried by the penalty contact
    CHECK(-w.probe == Approx(sigma_p).epsilon(0.10));
  }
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
