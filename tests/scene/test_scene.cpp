// SPDX-License-Identifier: MIT
// The driver: lattices, contact, health check, re-sorting, thread independence, probes.
#include <catch2/catch.hpp>

#include "shatter/scene/flyer_plate.hpp"
#include "shatter/scene/simulation.hpp"

using namespace shatter;

namespace {
struct Elastic1 : SchemeDefaults<1> {};
struct Elastic2 : SchemeDefaults<2> {};
struct Ordinary1 : SchemeDefaults<1> {
  using Interaction = sph::AllNeighbours;
};
const auto sic = material::make_elastic(3215.0, 449e9, 0.16);

}  // namespace

TEST_CASE("Lattice fills a box with whole rows; bad boxes are rejected by name", "[scene]") {
  scene::Box<2> box{Vec<2>(0, 0), Vec<2>(1.0, 0.5)};
  const auto pts = scene::lattice(box, 0.1);
  CHECK(pts.size() == 50);
  CHECK(pts.front().x() == Approx(0.05));
  CHECK(pts.back().y() == Approx(0.45));
  try {
    scene::lattice(scene::Box<2>{Vec<2>(0, 0), Vec<2>(1.0, -0.5)}, 0.1, "tile");
    FAIL("no throw");
  } catch (const ParameterError& e) {
    CHECK(std::string(e.what()).find("tile: box extent along axis 1 = -0.5 m") !=
          std::string::npos);
  }
  CHECK_THROWS_AS(scene::lattice(box, -0.1), ParameterError);
}

TEST_CASE(
    "A simulation without bodies, or with a kernel too short for the connectivity, is "
    "rejected",
    "[scene]") {
  Simulation<Elastic2> empty;
  CHECK_THROWS_AS(empty.initialise(), ParameterError);
  Simulation<Elastic2> short_kernel;
  auto b = scene::box_body<2>("plate", Vec<2>(0, 0), Vec<2>(1e-3, 1e-3), 1e-4, Vec<2>::Zero());
  b.h_ratio = 0.6;  // support 1.2 spacings does not reach the diagonal neighbours (1.41)
  short_kernel.add_body(b, sic);
  CHECK_THROWS_WITH(short_kernel.initialise(), Catch::Contains("kernel must reach"));
}

TEST_CASE("Penalty contact pushes when closer than a spacing and never pulls", "[scene]") {
  Particles<1> ps;
  ps.resize(2);
  const double dp = 1e-4;
  for (int i = 0; i < 2; ++i) {
    ps.m[i] = 3215 * dp;
    ps.rho[i] = 3215;
    ps.c[i] = 12000;
    ps.body[i] = std::uint16_t(i);
  }
  neighbour::PairList pl;
  pl.offset = {0, 1, 2};
  pl.index = {1, 0};
  const std::vector<double> spacing{dp, dp};
  sph::PenaltyContact contact(1.0);
  // Overlapping by 1% of a spacing: equal and opposite repulsion k * 0.01 dp / m.
  ps.x[0] = Vec<1>(0.0);
  ps.x[1] = Vec<1>(0.99 * dp);
  contact.add_forces(ps, pl, std::span<const double>(spacing));
  const double k = 1.0 * 3215 * 12000.0 * 12000.0 / dp;  // kappa M s^(Dim-2), 1D
  CHECK(ps.a[0][0] == Approx(-k * 0.01 * dp / ps.m[0]));
  CHECK(ps.a[1][0] == Approx(-ps.a[0][0]));
  CHECK(contact.energy(ps, pl, std::span<const double>(spacing)) ==
        Approx(0.5 * k * 1e-4 * dp * dp));
  // Just apart: no force at all (no tension across a contact).
  ps.a[0].setZero();
  ps.a[1].setZero();
  ps.x[1] = Vec<1>(1.01 * dp);
  contact.add_forces(ps, pl, std::span<const double>(spacing));
  CHECK(ps.a[0][0] == 0.0);
  CHECK(ps.a[1][0] == 0.0);
}

TEST_CASE("Two blocks collide through contact, separate, and conserve momentum", "[scene]") {
  // Identical elastic blocks closing at 2 x 20 m/s: the symmetric impact reverses both
  // velocities once the waves have reflected (elastic rebound), no tension holds them.
  Simulation<Elastic2> sim;
  const double dp = 2e-4, L = 2e-3;
  sim.add_body(scene::box_body<2>("left", Vec<2>(-L, 0), Vec<2>(0, 4 * L), dp, Vec<2>(20, 0)), sic);
  sim.add_body(scene::box_body<2>("right", Vec<2>(0, 0), Vec<2>(L, 4 * L), dp, Vec<2>(-20, 0)),
               sic);
  scene::BodyMeanVelocity left(0), right(1);
  scene::EnergyTally<2> tally(1);
  const double cl = scene::longitudinal_speed(sic);
  sim.run(6 * L / cl, left, right, tally);
  // (The rebound speed of 2D blocks is not known in closed form, part of the energy stays in
  // their vibration; the rebound is checked against the exact 1D solution below.)
  CHECK(sim.contact_energy() == 0.0);  // no contact spring is compressed any more
  const auto& ps = sim.particles();
  double left_face = -1, right_face = 1;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.body[i] == 0) left_face = std::max(left_face, ps.x[i][0]);
    if (ps.body[i] == 1) right_face = std::min(right_face, ps.x[i][0]);
  }
  CHECK(right_face - left_face > dp);  // separated: the gap exceeds the contact distance
  const double p0 = tally.momentum().front().cwiseAbs().maxCoeff();
  double pmax = 0;
  for (const auto& m : tally.momentum()) pmax = std::max(pmax, m.cwiseAbs().maxCoeff());
  const double scale = 2 * sim.particles().size() / 2 * sim.particles().m[0] * 20.0;
  CHECK(p0 < 1e-12 * scale);
  CHECK(pmax < 1e-12 * scale);  // total momentum stays zero to round-off
}

TEST_CASE("Equal elastic bars meeting through penalty contact rebound at their impact speed",
          "[scene][contact]") {
  // 1D: two identical SiC bars of length L closing at 2 x 10 m/s. Exact (elastic, equal
  // impedances; Meyers 1994, Dynamic Behavior of Materials, ch. 2): the compression waves run to
  // the free ends and back; the contact force is rho C_l v throughout, so each bar's mean
  // velocity falls linearly from v to -v and the bars part after 2L/C_l, each at exactly its
  // impact speed, reversed. C_l = 12195.2 m/s from E, nu, rho (tests/material), written here.
  struct Bars : SchemeDefaults<1> {};
  const double L = 2e-3, v = 10.0, cl = 12195.2;
  auto collide = [&](double dp) {
    Simulation<Bars> sim;
    sim.viscosity = sph::MonaghanViscosity(0.5, 0.5);  // the examples' elastic setting
    sim.add_body(scene::box_body<1>("left", Vec<1>(-L), Vec<1>(0.0), dp, Vec<1>(v)), sic);
    sim.add_body(scene::box_body<1>("right", Vec<1>(0.0), Vec<1>(L), dp, Vec<1>(-v)), sic);
    scene::BodyMeanVelocity left(0), right(1);
    sim.run(3 * L / cl, left, right);    // past the separation at 2L/C_l = 0.33 us
    CHECK(sim.contact_energy() == 0.0);  // parted: no contact spring compressed
    CHECK(right.velocity().back() == Approx(-left.velocity().back()).epsilon(1e-9));
    // Mean velocity of the left bar at 1.5 L/C_l, in contact: exact v (1 - 1.5) = -0.5 v;
    // measured -0.507 v and -0.505 v; tolerance 0.05 v.
    const auto& ts = left.time();
    const auto k = std::size_t(std::lower_bound(ts.begin(), ts.end(), 1.5 * L / cl) - ts.begin());
    CHECK(left.velocity().at(k) == Approx(-0.5 * v).margin(0.05 * v));
    return -left.velocity().back() / v;  // rebound coefficient
  };
  // The energy the viscosity takes from the fronts shrinks with the spacing: rebound measured
  // 0.947 at 25 um and 0.963 at 12.5 um (160 particles per bar); within 5% at the finer.
  const double coarse = collide(2.5e-5), fine = collide(1.25e-5);
  CHECK(fine == Approx(1.0).epsilon(0.05));
  CHECK(1 - fine < 0.8 * (1 - coarse));  // converging (0.037 against 0.053)
}

TEST_CASE("A pre-stressed block in rigid rotation: the stress co-rotates, S = R S0 R^T",
          "[scene][objective]") {
  // 2D plane strain, SiC block 4 mm square, uniform deviatoric pre-stress S0, velocity
  // v = omega z x (x - centre): zero strain rate, spin omega. The Jaumann rate rotates the
  // stress with the material, S(t) = R(theta) S0 R(theta)^T, theta = omega t (a flipped spin
  // sign rotates it by -theta). The free faces are not in equilibrium with S0; their release
  // waves travel at C_l with precursors a few h ahead, so the check uses particles more than
  // C_l t + 8 spacings inside. Only the in-plane anisotropic part (S_xy, (S_xx - S_yy)/2) is
  // compared: the particles start without centripetal acceleration, drift outwards by
  // (omega t)^2 / 2 and the in-plane isotropic stretch that gives adds to S_xx and S_yy alike.
  Simulation<Elastic2> sim;
  const double dp = 1e-4, L = 2e-3, omega = 6e5;  // rad/s; corner speed 1.7 km/s < C_l / 7
  sim.add_body(scene::box_body<2>("block", Vec<2>(-L, -L), Vec<2>(L, L), dp), sic);
  sim.initialise();
  auto& ps = sim.particles();
  Mat3<double> S0;
  S0 << 0.6e9, 0.3e9, 0, 0.3e9, -0.2e9, 0, 0, 0, -0.4e9;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.S[i] = Particles<2>::Stress::from(S0);
    ps.v[i] = omega * Vec<2>(-ps.x[i][1], ps.x[i][0]);
  }
  for (int k = 0; k < 10; ++k) sim.step();
  const double t = sim.time(), theta = omega * t;  // 0.0158 rad
  const double cl = 12195.2;                       // from E, nu, rho (tests/material)
  const double reach = L - cl * t - 8 * dp;        // 0.88 mm
  Eigen::Matrix2d R;
  R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  const Eigen::Matrix2d S0p = S0.topLeftCorner<2, 2>();
  const Eigen::Matrix2d Se = R * S0p * R.transpose();
  // Exact increments: Delta S_xy = 12.5 MPa, Delta (S_xx - S_yy)/2 = -9.7 MPa.
  const double dxy = Se(0, 1) - S0p(0, 1);
  const double dan = 0.5 * (Se(0, 0) - Se(1, 1) - S0p(0, 0) + S0p(1, 1));
  std::size_t n = 0;
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.x[i].norm() > reach) continue;
    ++n;
    const Mat3<double> S = ps.S[i].matrix();
    worst =
        std::max({worst, std::abs(S(0, 1) - S0(0, 1) - dxy) / std::abs(dxy),
                  std::abs(0.5 * (S(0, 0) - S(1, 1) - S0(0, 0) + S0(1, 1)) - dan) / std::abs(dan)});
  }
  INFO("theta " << theta << ", " << n << " interior particles, worst relative error of the "
                << "rotation increment " << worst);
  REQUIRE(n > 100);
  // Measured 1.0e-4 of the increment; tolerance 1e-3 (a flipped spin is off by 200%).
  CHECK(worst < 1e-3);
}

TEST_CASE("The fused step (pass 1 + material in one loop) equals the separate passes, bit for bit",
          "[scene]") {
  // Simulation::material_update computes each particle's velocity gradient and updates its
  // material in the same loop. That is only right if pass 1 at i reads nothing another
  // particle's update writes (it reads x, v, m, h of the neighbours and rho_i). Redo one step
  // by hand with the separate library passes on a copy and compare every field exactly.
  Simulation<Elastic2> sim;
  sim.add_body(scene::box_body<2>("block", Vec<2>(0, 0), Vec<2>(3e-3, 2e-3), 2e-4, Vec<2>(0, 0)),
               sic);
  sim.initialise();
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)  // shear, stretch and rotation, tens of m/s
    ps.v[i] = Vec<2>(3e4 * ps.x[i][1] + 1e4 * ps.x[i][0], -2e4 * ps.x[i][0] + 5e3 * ps.x[i][1]);
  sim.step();                  // forces and rates of the new velocity field
  auto ref = sim.particles();  // state at the start of the compared step
  const double dt = sim.dt();
  sim.step();

  sim.integrator.kick(ref, 0.5 * dt);
  sim.integrator.drift(ref, dt);
  std::vector<SymMat<2>> C;
  std::vector<Mat<2>> L, A;
  sph::velocity_gradient_pass<Elastic2::Kernel>(ref, sim.pairs(), sim.correction, C, L);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    material::Point<double> pt;
    pt.rho = ref.rho[i], pt.e = ref.e[i], pt.S = ref.S[i].matrix(), pt.p = ref.p[i];
    std::decay_t<decltype(sic)>::State st{};
    material::step_point(sic, embed3<2>(L[i]), dt, pt, st);
    ref.rho[i] = pt.rho, ref.e[i] = pt.e, ref.p[i] = pt.p, ref.c[i] = pt.c;
    ref.S[i] = Particles<2>::Stress::from(pt.S);
  }
  std::vector<double> de(ref.size());
  sph::force_pass<Elastic2::Kernel>(ref, sim.pairs(), sim.correction, C, sim.viscosity, A,
                                    sph::StoreHeating<double>{de.data()});
  sim.integrator.kick(ref, 0.5 * dt);
  for (std::size_t i = 0; i < ref.size(); ++i) ref.e[i] += dt * de[i];

  const auto& got = sim.particles();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    differ += got.x[i] != ref.x[i] || got.v[i] != ref.v[i] || got.a[i] != ref.a[i] ||
              got.rho[i] != ref.rho[i] || got.e[i] != ref.e[i] || got.p[i] != ref.p[i] ||
              got.S[i].c != ref.S[i].c;
  CHECK(differ == 0);
  double max_rate = 0;  // the step did something: density changed at 1e-5 relative and more
  for (std::size_t i = 0; i < ref.size(); ++i)
    max_rate = std::max(max_rate, std::abs(got.rho[i] / 3215.0 - 1));
  CHECK(max_rate > 1e-6);
}

TEST_CASE("Verlet contact candidates give the same run as a contact search every step", "[scene]") {
  // The candidate list holds pairs within (1 + skin) spacings and is searched again only once
  // the bound sum(dt max|v|) on any displacement reaches skin/2 (or after a re-sort). skin = 0
  // searches every step. The penalty acts below one spacing and rows are sorted, so the
  // forces are summed in the same order: the runs must agree bit for bit. Ordinary SPH also
  // re-sorts the particles every 3 steps, which must invalidate the list.
  auto collide = [](auto sim, double skin) {
    const double dp = 2e-4, L = 2e-3;
    sim.contact.skin = skin;
    sim.add_body(scene::box_body<2>("left", Vec<2>(-L, 0), Vec<2>(0, 2 * L), dp, Vec<2>(60, 5)),
                 sic);
    sim.add_body(scene::box_body<2>("right", Vec<2>(0, 0), Vec<2>(L, 2 * L), dp, Vec<2>(-60, 0)),
                 sic);
    sim.run(2 * L / scene::longitudinal_speed(sic));
    return sim;
  };
  struct Ordinary2 : SchemeDefaults<2> {
    struct Interaction : sph::AllNeighbours {
      Interaction() { resort_interval = 3; }
    };
  };
  auto compare = [&](auto proto, std::size_t resort_interval) {
    const auto every = collide(proto, 0.0);
    const auto verlet = collide(proto, 0.5);
    REQUIRE(every.step_count() == verlet.step_count());
    CHECK(every.contact_searches() == every.step_count() + 1);
    // At most one search per re-sort, far fewer without (a particle moves ~0.4% of a spacing
    // per step here, the bound reaches skin/2 after tens of steps).
    CHECK(verlet.contact_searches() <= verlet.step_count() / resort_interval + 1);
    if (resort_interval > 1)
      CHECK(verlet.contact_searches() >= verlet.step_count() / resort_interval);
    if (resort_interval == 1) CHECK(verlet.contact_searches() * 10 < verlet.step_count());
    const auto &a = every.particles(), &b = verlet.particles();
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) differ += a.x[i] != b.x[i] || a.v[i] != b.v[i];
    CHECK(differ == 0);
    CHECK(every.contact_energy() == verlet.contact_energy());
  };
  compare(Simulation<Elastic2>{}, 1);
  compare(Simulation<Ordinary2>{}, 3);
}

TEST_CASE("Health check stops with step, particle id, position and cause", "[scene]") {
  auto make = [] {
    Simulation<Elastic1> sim;
    sim.add_body(scene::box_body<1>("bar", Vec<1>(0.0), Vec<1>(2e-3), 1e-4, Vec<1>(0.0)), sic);
    sim.initialise();
    return sim;
  };
  {
    auto sim = make();
    auto& ps = sim.particles();
    // A NaN stress spreads to the neighbours' accelerations in the pair pass before the check
    // runs; the check reports the lowest index that is bad, so poison index 0 to know which
    // particle it must name.
    ps.S[0].c[0] = std::nan("");
    const auto id = ps.id[0];
    CHECK_THROWS_WITH(sim.step(), Catch::Contains(fmt::format("particle {} ", id)) &&
                                      Catch::Contains("step 1") && Catch::Contains("not finite"));
  }
  {
    auto sim = make();
    sim.particles().v[3][0] = 1e7;  // far beyond 10 x the sound speed
    CHECK_THROWS_WITH(sim.step(), Catch::Contains("runaway velocity"));
  }
  {
    auto sim = make();
    sim.health.min_dt_fraction = 2.0;  // any step is "collapsed" against twice the first
    CHECK_THROWS_WITH(sim.step(), Catch::Contains("time step collapsed"));
  }
}

TEST_CASE("Results do not depend on the thread count", "[scene]") {
  scene::FlyerPlateConfig cfg;
  cfg.spacing = 0.391e-3;
  cfg.width = 8e-3;
  cfg.end_time = 0.4e-6;
  set_thread_count(1);
  const auto a = scene::run_flyer_plate<Elastic2>(cfg, sic);
  set_thread_count(2);
  const auto b = scene::run_flyer_plate<Elastic2>(cfg, sic);
  REQUIRE(a.velocity.size() == b.velocity.size());
  for (std::size_t k = 0; k < a.velocity.size(); ++k) CHECK(a.velocity[k] == b.velocity[k]);
  CHECK(a.energies.back().total() == b.energies.back().total());
}

TEST_CASE("Ordinary SPH re-sorts particles by cell without changing the result", "[scene]") {
  scene::FlyerPlateConfig cfg;
  cfg.end_time = 1.2e-6;
  const auto a = scene::run_flyer_plate<Ordinary1>(cfg, sic);  // re-sorts every 25 steps
  // Same run in a scheme that never re-sorts after the start: sums run in another order, so
  // results agree to round-off only.
  struct NoResort : SchemeDefaults<1> {
    struct Interaction : sph::AllNeighbours {
      Interaction() { resort_interval = 1 << 30; }
    };
  };
  const auto b = scene::run_flyer_plate<NoResort>(cfg, sic);
  REQUIRE(a.velocity.size() == b.velocity.size());
  for (std::size_t k = 0; k < a.velocity.size(); ++k)
    CHECK(a.velocity[k] == Approx(b.velocity[k]).margin(1e-9 * cfg.velocity));
  CHECK(a.l1_error < 0.15);  // ordinary SPH also follows the pulse (full scoring: verification)
}

TEST_CASE("The free-surface probe takes the rear row within one spacing of the centre line",
          "[scene]") {
  scene::FlyerPlateConfig cfg;
  cfg.spacing = 0.391e-3;
  cfg.width = 8 * 0.391e-3;
  cfg.end_time = 1e-8;
  const auto r = scene::run_flyer_plate<Elastic2>(cfg, sic);
  CHECK(r.probe_particles == 2);  // rows at y = +-s/2 (the next ones at +-3s/2 are too far)
}

TEST_CASE("A thickness that is no multiple of the spacing leaves no gap at the impact face",
          "[scene]") {
  // 2 mm / 0.1414 mm = 14.14 rows: the flyer is laid from the impact plane outwards (14 rows),
  // so the facing rows still start one spacing apart and the pulse arrives on time.
  scene::FlyerPlateConfig cfg;
  cfg.flyer_thickness = 2e-3;
  cfg.target_thickness = 4e-3;
  cfg.spacing = 0.1414e-3;
  cfg.end_time = 0.5e-6;
  const auto r = scene::run_flyer_plate<Elastic1>(cfg, sic);
  CHECK(r.exact.w == Approx(14 * cfg.spacing));
  CHECK(std::abs(r.arrival_time_s - r.exact.arrival()) < cfg.h_ratio * cfg.spacing / r.exact.cl);
}
