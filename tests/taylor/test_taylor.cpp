// SPDX-License-Identifier: MIT
// The Taylor impact (examples/taylor_bar): the Johnson-Cook projectile model's own check against
// the code-to-code reference of shared/reference/impact-cases.md §4 (T1, 42CrMo4, 32.4 x 6.4 mm
// at 287 m/s, 80 us, frictionless rigid wall: DynELA / Abaqus axisymmetric final length 26.52 /
// 26.56 mm, face diameter 11.15 / 11.16 mm; 3D 26.52 / 26.55 and 11.18 / 11.22 mm), with the
// tolerances of §4 (length 2%, face diameter 4%), and the two formulations against each other.
#include <catch2/catch.hpp>

#include <cmath>

#include "taylor_bar/case.hpp"

using namespace shatter;

namespace {
constexpr double L_ref = 0.5 * (26.52e-3 + 26.56e-3), D_ref = 0.5 * (11.15e-3 + 11.16e-3);

/// The axisymmetric run at 0.4 mm (R0/8), half the default spacing's resolution (~5 s).
cases::TaylorResult coarse_axisymmetric() {
  cases::TaylorConfig cfg;
  cfg.spacing = 0.4e-3;
  return cases::run_taylor_axisymmetric(cfg);
}
}  // namespace

TEST_CASE("Taylor bar, axisymmetric, default spacing: final length and face diameter of T1",
          "[taylor]") {
  const auto r = cases::run_taylor_axisymmetric(cases::TaylorConfig{});  // 0.2 mm (R0/16)
  INFO("L " << r.final_length_m << " m, D " << r.face_diameter_m << " m, eps_p "
            << r.max_plastic_strain << ", T " << r.max_temperature_k << " K, closure "
            << r.energy_closure << ", particles " << r.particles << ", steps " << r.steps);
  REQUIRE(r.health_failure.empty());
  // Measured 26.535 mm (-0.02%) and 10.912 mm (-2.2%).
  CHECK(std::abs(r.final_length_m / L_ref - 1) < 0.02);
  CHECK(std::abs(r.face_diameter_m / D_ref - 1) < 0.04);
  // The impact energy (336 J) is accounted for: kinetic + internal + wall springs, 5e-4 measured.
  CHECK(r.energy_closure < 0.01);
  REQUIRE(!r.energies.empty());
  CHECK(r.energies.front().kinetic ==
        Approx(0.5 * 7830 * M_PI * 3.2e-3 * 3.2e-3 * 32.4e-3 * 287 * 287).epsilon(1e-9));
  // Nearly all of it is plastic work by 80 us (the bar has stopped and rebounds elastically).
  CHECK(r.energies.back().plastic_work > 0.85 * r.energies.front().kinetic);
  CHECK(r.energies.back().kinetic < 0.02 * r.energies.front().kinetic);
  // Refinement 0.4 -> 0.2 mm moves both figures towards the reference (measured: length
  // +0.26% -> -0.02%, face diameter -7.3% -> -2.2%).
  const auto coarse = coarse_axisymmetric();
  INFO("0.4 mm: L " << coarse.final_length_m << " m, D " << coarse.face_diameter_m << " m");
  REQUIRE(coarse.health_failure.empty());
  CHECK(std::abs(r.final_length_m / L_ref - 1) < std::abs(coarse.final_length_m / L_ref - 1));
  CHECK(std::abs(r.face_diameter_m / D_ref - 1) < std::abs(coarse.face_diameter_m / D_ref - 1));
}

TEST_CASE("Taylor bar: axisymmetric and 3D agree on the length at one spacing", "[taylor]") {
  // At 0.4 mm (R0/8) both discretisations carry the same SPH error; the formulations must agree
  // within 1% on the length (the cross-check). 3D: a quarter model on two symmetry
  // planes. Coarse for CI; the default spacing's 3D figures are in the example's README.
  cases::TaylorConfig cfg;
  cfg.spacing = 0.4e-3;
  const auto axi = coarse_axisymmetric();
  cfg.formulation = "3d";
  const auto d3 = cases::run_taylor_3d(cfg);
  INFO("axi L " << axi.final_length_m << " D " << axi.face_diameter_m << "; 3D L "
                << d3.final_length_m << " D " << d3.face_diameter_m);
  REQUIRE(axi.health_failure.empty());
  REQUIRE(d3.health_failure.empty());
  CHECK(std::abs(axi.final_length_m / d3.final_length_m - 1) < 0.01);
  CHECK(d3.energy_closure < 0.01);
  // Mass of the quarter lattice times 4 against the cylinder (the lattice's staircase edge).
  CHECK(d3.energies.front().kinetic == Approx(axi.energies.front().kinetic).epsilon(0.05));
  // Measured: 3D at 0.4 mm 26.585 mm, 0.09% from r-z. The 3D run's own convergence (26.59 ->
  // 26.20 mm at 0.2 mm, 2,000 s) is the example README's table, too long for the suite.
}

TEST_CASE("Taylor bar: friction on the wall holds the face back", "[taylor]") {
  // Coulomb friction at the wall resists the radial spreading of the face: the face diameter
  // falls with mu while the length barely moves (impact-cases.md §4: friction-insensitive
  // length, T5's mushroom 1 mm smaller welded than frictionless).
  cases::TaylorConfig cfg;
  cfg.spacing = 0.4e-3;
  const auto free = cases::run_taylor_axisymmetric(cfg);
  cfg.friction = 0.3;
  const auto rough = cases::run_taylor_axisymmetric(cfg);
  INFO("D " << free.face_diameter_m << " -> " << rough.face_diameter_m << ", L "
            << free.final_length_m << " -> " << rough.final_length_m);
  CHECK(rough.face_diameter_m < free.face_diameter_m - 0.25e-3);
  CHECK(std::abs(rough.final_length_m / free.final_length_m - 1) < 0.02);
  CHECK(rough.energies.back().boundary_work < 0);  // friction dissipates
}

TEST_CASE("Taylor bar: bad input is refused by name", "[taylor]") {
  cases::TaylorConfig cfg;
  cfg.material = "sic-jh1";
  CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("Johnson-Cook preset"));
  cfg = {};
  cfg.formulation = "2d";
  CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("axisymmetric or 3d"));
  cfg = {};
  cfg.spacing = 1e-300;
  CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("particle count"));
  cfg = {};
  cfg.spacing = std::nan("");
  CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("spacing"));
}
