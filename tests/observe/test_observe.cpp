// SPDX-License-Identifier: MIT
// Observers: Lagrangian tracer, Eulerian gauge (Shepard interpolation), face probe. Checked
// against fields set by hand (constant, linear, prescribed stress), rigid translation, and
// observe::FreeSurfaceProbe.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "shatter/boundary/symmetry_plane.hpp"
#include "shatter/io/csv.hpp"
#include "shatter/observe/energies.hpp"
#include "shatter/observe/face_probe.hpp"
#include "shatter/observe/gauge.hpp"
#include "shatter/observe/output.hpp"
#include "shatter/observe/probes.hpp"
#include "shatter/observe/tracer.hpp"
#include "shatter/scene/body.hpp"
#include "shatter/solver/simulation.hpp"

using namespace shatter;

namespace {
struct Elastic2 : SchemeDefaults<2> {};
struct Elastic3 : SchemeDefaults<3> {};
// Ordinary SPH re-sorting by cell every other step.
struct Resorting2 : SchemeDefaults<2> {
  struct Interaction : sph::AllNeighbours {
    Interaction() { resort_interval = 2; }
  };
};
const auto sic = material::make_elastic(3215.0, 449e9, 0.16);  // rho [kg/m^3], E [Pa], nu
constexpr double s = 1e-4;                                     // spacing [m]

/// A block of nx x ny spacings with its lower corner at the origin, at rest.
template <class S>
Simulation<S> block_2d(int nx, int ny, Vec<2> velocity = Vec<2>::Zero()) {
  Simulation<S> sim;
  sim.add_body(scene::box_body<2>("block", Vec<2>(0, 0), Vec<2>(nx * s, ny * s), s, velocity), sic);
  sim.initialise();
  return sim;
}

/// Takes one sample of every observer at the current time (run to now: start, no step, end).
template <class Sim, class... Obs>
void sample_now(Sim& sim, Obs&... obs) {
  sim.run(sim.time(), obs...);
}
}  // namespace

TEST_CASE(
    "Gauge: Shepard interpolation is exact for a constant field, and for a linear one "
    "where the neighbours lie symmetric",
    "[observe]") {
  // 20 x 20 block, h = 1.2 s, Wendland C2 (support 2h = 2.4 s): an interior gauge 5 spacings
  // in sees a full kernel. Shepard: A(x) = sum V_j W_j A_j / sum V_j W_j, so a constant A is
  // reproduced to round-off anywhere, and a linear A = a + B x gives a + B xbar with xbar the
  // W-weighted centroid of the neighbours: exact where the lattice is symmetric about x (a
  // particle or a cell corner), elsewhere off by B (xbar - x), a lattice quadrature error of
  // the first moment that the symmetric kernel keeps small in the interior; next to a free
  // surface xbar shifts inwards by O(h).
  auto sim = block_2d<Elastic2>(20, 20);
  auto& ps = sim.particles();
  const Vec<2> a(30.0, -12.0);
  Mat<2> B;
  B << 4e4, -1.5e4, 2.5e4, 1e4;  // [1/s]: tens of m/s across the 2 mm block
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = a + B * ps.x[i];
  const double vscale = (B * Vec<2>(20 * s, 20 * s)).norm() + a.norm();

  const Vec<2> on_particle(10.5 * s, 7.5 * s), on_corner(8 * s, 11 * s);
  const Vec<2> generic(9.27 * s, 10.61 * s), near_edge(0.3 * s, 10.2 * s);
  const Vec<2> outside(-3 * s, 10 * s);  // 3 spacings off the face: beyond 2.4 s of any particle
  observe::Gauge<2> g1(on_particle), g2(on_corner), g3(generic), g4(near_edge), g5(outside);
  sample_now(sim, g1, g2, g3, g4, g5);
  auto value = [](const observe::Gauge<2>& g, int d) { return g.velocity(d).front(); };
  for (const auto* g : {&g1, &g2}) {
    const Vec<2> exact = a + B * g->point();
    CHECK(g->valid().front() == 1);
    CHECK(std::abs(value(*g, 0) - exact[0]) <= 1e-12 * vscale);
    CHECK(std::abs(value(*g, 1) - exact[1]) <= 1e-12 * vscale);
  }
  {
    // Generic interior point: the continuous Shepard interpolant of a linear field is exact
    // (symmetric kernel, full support); the lattice sum is off by B (xbar - x), which at a fixed
    // h / s scales with s but with a small constant: 0.74% and 0.29% of |B| s measured (0.037
    // and 0.015 m/s against |B| s = 5 m/s); 2% bounds it.
    const Vec<2> exact = a + B * g3.point();
    const double bs = B.norm() * s;
    CHECK(std::abs(value(g3, 0) - exact[0]) <= 2e-2 * bs);
    CHECK(std::abs(value(g3, 1) - exact[1]) <= 2e-2 * bs);
    // At the edge the centroid moves inwards: the error is of order |B| h, not zero (0.29 |B| s
    // measured, 1.44 m/s).
    const Vec<2> edge = a + B * g4.point();
    CHECK(std::abs(value(g4, 0) - edge[0]) > 5e-2 * bs);
    CHECK(std::abs(value(g4, 0) - edge[0]) <= 2.4 * bs);
  }
  CHECK(g5.valid().front() == 0);
  CHECK(g5.neighbours().front() == 0);
  CHECK(std::isnan(value(g5, 0)));
  CHECK(std::isnan(g5.stress(0, 0).front()));
  CHECK(std::isnan(g5.pressure().front()));

  // A constant field: exact also next to the edge, where only part of the kernel is covered.
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = a;
  observe::Gauge<2> c_edge(near_edge), c_corner(Vec<2>(0.1 * s, 0.1 * s));
  sample_now(sim, c_edge, c_corner);
  for (const auto* g : {&c_edge, &c_corner}) {
    CHECK(std::abs(value(*g, 0) - a[0]) <= 1e-13 * a.norm());
    CHECK(std::abs(value(*g, 1) - a[1]) <= 1e-13 * a.norm());
  }
}

TEST_CASE("Gauge and tracer read a prescribed stress: uniaxial in 2D, a full tensor in 3D",
          "[observe]") {
  SECTION("2D block in uniaxial tension, at rest") {
    // sigma = diag(sigma0, 0, 0), tension positive: p = -sigma0 / 3 (compression positive),
    // S = sigma + p I. A constant field: the gauge reproduces it to round-off.
    auto sim = block_2d<Elastic2>(12, 10);
    const double sigma0 = 1.5e8;  // [Pa]
    auto& ps = sim.particles();
    Mat3<double> sigma = Mat3<double>::Zero();
    sigma(0, 0) = sigma0;
    const double p = -sigma.trace() / 3;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      ps.p[i] = p;
      ps.S[i] = Particles<2>::Stress::from(sigma + p * Mat3<double>::Identity());
    }
    observe::Gauge<2> gauge(Vec<2>(6.2 * s, 4.9 * s), 1, 0);
    observe::Tracer<2> tracer(Vec<2>(3 * s, 3 * s));
    sample_now(sim, gauge, tracer);
    for (const auto* h : std::initializer_list<const observe::PointHistory<2>*>{&gauge, &tracer}) {
      CHECK(h->stress(0, 0).front() == Approx(sigma0).epsilon(1e-12));
      CHECK(std::abs(h->stress(1, 1).front()) <= 1e-12 * sigma0);
      CHECK(std::abs(h->stress(2, 2).front()) <= 1e-12 * sigma0);
      CHECK(std::abs(h->stress(0, 1).front()) <= 1e-12 * sigma0);
      CHECK(h->pressure().front() == Approx(-sigma0 / 3).epsilon(1e-12));
      CHECK(h->damage().front() == 0.0);
    }
  }
  SECTION("3D block with all six components") {
    Simulation<Elastic3> sim;
    sim.add_body(scene::box_body<3>("cube", Vec<3>(0, 0, 0), Vec<3>(7 * s, 7 * s, 7 * s), s), sic);
    sim.initialise();
    Mat3<double> sigma;
    sigma << -2e8, 3e7, -4e7, 3e7, 5e7, 6e7, -4e7, 6e7, -1e8;  // [Pa]
    const double p = -sigma.trace() / 3;
    auto& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      ps.p[i] = p;
      ps.S[i] = Particles<3>::Stress::from(sigma + p * Mat3<double>::Identity());
    }
    observe::Gauge<3> gauge(Vec<3>(3.4 * s, 3.6 * s, 3.1 * s));
    sample_now(sim, gauge);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        CHECK(std::abs(gauge.stress(i, j).front() - sigma(i, j)) <= 1e-12 * 2e8);
    CHECK(gauge.pressure().front() == Approx(p).epsilon(1e-12));
    const auto c = gauge.columns();
    CHECK(c.header.size() == 1 + 1 + 3 + 6 + 2);
  }
}

TEST_CASE("Tracer: in a rigid translation the traced particle moves as x0 + v t", "[observe]") {
  // A free block with a uniform velocity has no velocity gradient, so no stress, no force and
  // no viscosity: the drift moves every particle by dt v exactly, up to the round-off of the
  // sums over steps.
  const Vec<2> v(120.0, -35.0);
  auto sim = block_2d<Elastic2>(10, 8, v);
  const Vec<2> point(4.3 * s, 2.6 * s);  // nearest particle centre: (4.5 s, 2.5 s)
  observe::Tracer<2> tracer(point, 5);
  observe::Gauge<2> gauge(Vec<2>(5 * s, 4 * s), 5, 0);
  sim.run(60 * sim.dt(), tracer, gauge);
  const Vec<2> x0 = tracer.initial_position();
  CHECK(x0[0] == Approx(4.5 * s));
  CHECK(x0[1] == Approx(2.5 * s));
  const auto& t = tracer.time();
  REQUIRE(t.size() >= 12);
  CHECK(t.size() == 1 + sim.step_count() / 5 + (sim.step_count() % 5 != 0));
  CHECK(t.back() == sim.time());
  double worst = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    for (int d = 0; d < 2; ++d) {
      worst = std::max(worst, std::abs(tracer.position(d)[k] - (x0[d] + v[d] * t[k])));
      CHECK(tracer.velocity(d)[k] == v[d]);
    }
  CHECK(worst <= 1e-12 * s);
  CHECK(tracer.stress(0, 0).back() == 0.0);
  CHECK(tracer.pressure().back() == 0.0);
  // The gauge sees the constant velocity go by (the block moved 0.01 s: still covered).
  CHECK(gauge.velocity(0).back() == Approx(v[0]).epsilon(1e-12));
  CHECK(gauge.valid().back() == 1);
  const auto c = tracer.columns();
  REQUIRE(c.header.size() == 1 + 2 + 2 + 4 + 2);
  CHECK(c.header[1] == "position_x_m");
  CHECK(c.header[3] == "velocity_x_m_per_s");
  CHECK(c.header[5] == "stress_xx_pa");
  CHECK(c.header[8] == "stress_xy_pa");
  CHECK(c.header[9] == "pressure_pa");
  for (const auto& col : c.data) CHECK(col.size() == t.size());
}

TEST_CASE("Re-sorting particles does not change which particle the tracer or face probe follow",
          "[observe]") {
  // Ordinary SPH re-sorts by cell every other step. A block at rest anchors the cell grid; a
  // second block flies off at 2 km/s, its particles cross cell boundaries and get new indices.
  // Each of its particles moves as x0 + v t, so following the wrong one would show as a jump
  // of a spacing.
  Simulation<Resorting2> sim;
  const Vec<2> v(2000.0, 0.0);
  sim.add_body(scene::box_body<2>("anchor", Vec<2>(-30 * s, 0), Vec<2>(-20 * s, 10 * s), s), sic);
  const auto mover =
      sim.add_body(scene::box_body<2>("mover", Vec<2>(0, 0), Vec<2>(10 * s, 10 * s), s, v), sic);
  sim.initialise();
  const auto ids0 = sim.particles().id;
  const auto version0 = sim.layout_version();
  observe::Tracer<2> tracer(Vec<2>(3.5 * s, 6.5 * s), 1, mover);
  observe::FaceProbe<2> face(mover, Vec<2>(-1, 0));  // its trailing face, moving at -v . n
  observe::FreeSurfaceProbe rear(mover);
  sim.run(150 * sim.dt(), tracer, face, rear);
  REQUIRE(sim.layout_version() > version0 + 50);
  REQUIRE(sim.particles().id != ids0);  // the order really changed
  const auto& ps = sim.particles();
  std::size_t i = 0;
  while (ps.id[i] != tracer.id()) ++i;
  CHECK(tracer.position(0).back() == ps.x[i][0]);
  CHECK(tracer.position(1).back() == ps.x[i][1]);
  double worst = 0;
  for (std::size_t k = 0; k < tracer.time().size(); ++k)
    for (int d = 0; d < 2; ++d)
      worst = std::max(worst, std::abs(tracer.position(d)[k] -
                                       (tracer.initial_position()[d] + v[d] * tracer.time()[k])));
  CHECK(worst <= 1e-10 * s);
  CHECK(tracer.initial_position()[0] == Approx(3.5 * s));
  CHECK(face.particles() == 10);
  for (double u : face.velocity()) CHECK(u == Approx(-v[0]).epsilon(1e-14));
  for (double u : rear.velocity()) CHECK(u == Approx(v[0]).epsilon(1e-14));
}

TEST_CASE("FaceProbe with n = +x and a radius of one spacing is the FreeSurfaceProbe",
          "[observe]") {
  // 2D flyer plate, 150 m/s: 1 x 2 mm flyer on a 2 x 2 mm target, 600 particles, to 0.3 us
  // (the pulse reaches the rear face at 2 mm / 12 km/s = 0.17 us, so the face moves).
  Simulation<Elastic2> sim;
  const double w = 1e-3;
  sim.add_body(scene::box_body<2>("flyer", Vec<2>(-w, -w), Vec<2>(0, w), s, Vec<2>(150, 0)), sic);
  const auto target =
      sim.add_body(scene::box_body<2>("target", Vec<2>(0, -w), Vec<2>(2 * w, w), s), sic);
  observe::FreeSurfaceProbe fsp(target);
  observe::FaceProbe<2> face(target, Vec<2>(1, 0), 1, s);
  observe::FaceProbe<2> whole(target, Vec<2>(1, 0), 10);
  observe::FaceProbe<2> flyer_back(0, Vec<2>(-1, 0), 10);
  const double r = 1 / std::sqrt(2.0);
  observe::FaceProbe<2> corner(target, Vec<2>(r, r), 10);
  sim.run(0.3e-6, fsp, face, whole, flyer_back, corner);
  REQUIRE(face.particles() == fsp.particles());
  CHECK(face.particles() == 2);
  CHECK(whole.particles() == 20);
  CHECK(corner.particles() == 1);  // the next diagonal row is s / sqrt(2) further in
  REQUIRE(face.time() == fsp.time());
  CHECK(face.velocity() == fsp.velocity());
  double vmax = 0;
  for (double u : face.velocity()) vmax = std::max(vmax, u);
  CHECK(vmax > 50.0);  // the pulse arrived: ~ v0 = 150 m/s free-surface velocity
  CHECK(flyer_back.velocity().front() == Approx(-150.0).epsilon(1e-14));
  CHECK(whole.velocity().size() == 1 + sim.step_count() / 10 + (sim.step_count() % 10 != 0));
  // Written with io::write_csv: the header names carry the units.
  const auto c = face.columns();
  const std::string path = "test_observe_face.csv";
  io::write_csv(path, c.header, c.data);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  CHECK(header == "time_s,normal_velocity_m_per_s");
  std::remove(path.c_str());
}

TEST_CASE("Gauge and tracer restricted to one body see only that body", "[observe]") {
  // Two blocks touching at x = 0, the left one moving at 100 m/s: a gauge on the interface
  // mixes both (a value strictly between), restricted to one body it reads that body's constant
  // velocity; a tracer restricted to a body picks that body's nearest particle.
  Simulation<Elastic2> sim;
  sim.add_body(scene::box_body<2>("left", Vec<2>(-6 * s, 0), Vec<2>(0, 6 * s), s, Vec<2>(100, 0)),
               sic);
  const auto right =
      sim.add_body(scene::box_body<2>("right", Vec<2>(0, 0), Vec<2>(6 * s, 6 * s), s), sic);
  const Vec<2> x(0.3 * s, 3 * s);  // nearer the right body's first row
  observe::Gauge<2> both(x), only_left(x, 1, 0), only_right(x, 1, right);
  observe::Tracer<2> any(x), in_left(x, 1, 0);
  sample_now(sim, both, only_left, only_right, any, in_left);
  CHECK(both.velocity(0).front() > 1.0);
  CHECK(both.velocity(0).front() < 99.0);
  CHECK(only_left.velocity(0).front() == Approx(100.0).epsilon(1e-14));
  CHECK(only_right.velocity(0).front() == 0.0);
  CHECK(any.initial_position()[0] == Approx(0.5 * s));
  CHECK(in_left.initial_position()[0] == Approx(-0.5 * s));
  CHECK(in_left.velocity(0).front() == 100.0);
}

TEST_CASE("Observers in 1D and 3D: a bar and a cube in uniform motion", "[observe]") {
  {
    struct Elastic1 : SchemeDefaults<1> {};
    Simulation<Elastic1> sim;
    sim.add_body(scene::box_body<1>("bar", Vec<1>(0.0), Vec<1>(20 * s), s, Vec<1>(-40.0)), sic);
    observe::Tracer<1> tracer(Vec<1>(7.2 * s));
    observe::Gauge<1> gauge(Vec<1>(10 * s));
    observe::FaceProbe<1> face(0, Vec<1>(-1.0));
    sim.run(20 * sim.dt(), tracer, gauge, face);
    CHECK(tracer.initial_position()[0] == Approx(7.5 * s));
    CHECK(tracer.position(0).back() ==
          Approx(7.5 * s - 40.0 * tracer.time().back()).epsilon(1e-13));
    CHECK(gauge.velocity(0).back() == Approx(-40.0).epsilon(1e-13));
    CHECK(face.particles() == 1);
    CHECK(face.velocity().back() == Approx(40.0).epsilon(1e-14));
    CHECK(tracer.columns().header.size() == 1 + 1 + 1 + 4 + 2);
  }
  {
    Simulation<Elastic3> sim;
    const Vec<3> v(10.0, -20.0, 30.0);
    sim.add_body(scene::box_body<3>("cube", Vec<3>(0, 0, 0), Vec<3>(6 * s, 6 * s, 6 * s), s, v),
                 sic);
    observe::Tracer<3> tracer(Vec<3>(3 * s, 3 * s, 3 * s), 4);
    observe::Gauge<3> gauge(Vec<3>(2.9 * s, 3.2 * s, 3.05 * s), 4);
    // Top face (n = +z) about the centre line: the 4 rows at (+-s/2, +-s/2) lie 0.71 s off it,
    // the next 8 at (+-3s/2, +-s/2) 1.58 s, so a radius of 1.5 s takes 4 and 1.6 s takes 12.
    observe::FaceProbe<3> top(0, Vec<3>(0, 0, 1), 4, 1.5 * s),
        top12(0, Vec<3>(0, 0, 1), 4, 1.6 * s);
    sim.run(10 * sim.dt(), tracer, gauge, top, top12);
    CHECK(top.particles() == 4);
    CHECK(top12.particles() == 12);
    CHECK(top.velocity().back() == Approx(30.0).epsilon(1e-14));
    for (int d = 0; d < 3; ++d) {
      CHECK(tracer.velocity(d).back() == v[d]);
      CHECK(gauge.velocity(d).back() == Approx(v[d]).epsilon(1e-13));
    }
    const auto c = tracer.columns();
    REQUIRE(c.header.size() == 1 + 3 + 3 + 6 + 2);
    CHECK(c.header[3] == "position_z_m");
    CHECK(c.header[12] == "stress_yz_pa");
  }
}

TEST_CASE("Observers reject bad parameters by name, value and range", "[observe]") {
  CHECK_THROWS_WITH(
      observe::FaceProbe<2>(0, Vec<2>(0, 0)),
      Catch::Contains("FaceProbe: direction length |n| = 0") && Catch::Contains("(a unit vector)"));
  CHECK_THROWS_WITH(observe::FaceProbe<3>(0, Vec<3>(1, 1, 0)),
                    Catch::Contains("direction length |n| = 1.41421"));
  CHECK_THROWS_WITH(observe::FaceProbe<2>(0, Vec<2>(1, 0), 1, -1e-3),
                    "FaceProbe: radius = -0.001 m is outside the allowed range (0, inf)");
  CHECK_THROWS_WITH(observe::Gauge<2>(Vec<2>(std::nan(""), 0)),
                    Catch::Contains("Gauge: point x = nan m"));
  auto sim = block_2d<Elastic2>(4, 4);
  observe::Gauge<2> gauge(Vec<2>(0, 0), 1, 3);
  CHECK_THROWS_WITH(sample_now(sim, gauge), Catch::Contains("Gauge: body index = 3"));
  observe::Tracer<2> tracer(Vec<2>(0, 0), 1, 1);
  CHECK_THROWS_WITH(sample_now(sim, tracer), Catch::Contains("Tracer: body index = 1"));
  // A radius that leaves no particle of the face (rows at +-s/2 from the centre line).
  observe::FaceProbe<2> thin(0, Vec<2>(1, 0), 1, 0.1 * s);
  CHECK_THROWS_WITH(sample_now(sim, thin), Catch::Contains("FaceProbe: probe particles = 0"));
}

TEST_CASE("VTK snapshots carry every per-particle field of the registry, without ghosts",
          "[observe]") {
  struct Half : SchemeDefaults<2> {
    using Boundaries = boundary::SymmetryPlanes<2>;
  };
  Simulation<Half> sim;
  sim.boundaries.add({Vec<2>(0, 0), Vec<2>(0, 1)});
  sim.add_body(scene::box_body<2>("block", Vec<2>(0, 0), Vec<2>(1e-3, 5e-4), 1e-4, Vec<2>(10, 0)),
               material::make_elastic(3215.0, 449e9, 0.16));
  const auto dir = std::filesystem::temp_directory_path() / "shatter_test_vtk";
  std::filesystem::create_directories(dir);
  observe::VtkSnapshots vtk(dir.string(), "block", 1.0);
  sim.run(3 * 1e-9, vtk);
  REQUIRE(vtk.written() == 2);                    // start and end
  REQUIRE(sim.particles().size() > sim.owned());  // there are ghosts
  std::ifstream in(dir / "block_0001.vtp");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  CHECK(s.find("NumberOfPoints=\"" + std::to_string(sim.owned()) + "\"") != std::string::npos);
  for (const char* name :
       {"velocity", "acceleration", "mass", "density", "smoothing_length", "internal_energy",
        "pressure", "sound_speed", "body", "id", "plastic_work", "viscous_heat", "stress",
        "von_mises", "damage", "intact_springs"})
    CHECK(s.find(std::string("Name=\"") + name + "\"") != std::string::npos);
  CHECK(s.find("Name=\"stress\" NumberOfComponents=\"6\"") != std::string::npos);
  CHECK(s.find("Name=\"position\"") == std::string::npos);  // those are the points
  std::filesystem::remove_all(dir);
}
