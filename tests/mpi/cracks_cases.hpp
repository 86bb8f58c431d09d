// SPDX-License-Identifier: MIT
// Cracks across the ranks (observe::cracks_of under solver::Mpi) against one process: included
// at the end of mpi_flyer_plate.cpp (one translation unit), whose scenes and helpers it uses
// (small_plate, Serial2, Mpi2, run_decomposed, add_half_impact, HalfFlowing2, rank, ranks).
#pragma once

#include <cmath>
#include <cstdio>

#include <shatter/observe/cracks.hpp>

namespace cracks_cases {

// The decomposed run's crack view `b` against the one process's `a`: the same springs (the
// pairs' creation ids, in order), each with the same status and body, centre and opening to the
// runs' own round-off differences (relative to `length` [m]), and the same length per body.
template <int Dim>
void check_same_cracks(const shatter::observe::CrackView<Dim>& a,
                       const shatter::observe::CrackView<Dim>& b, double length, const char* what) {
  REQUIRE(b.facets.size() == a.facets.size());
  REQUIRE(b.bodies.size() == a.bodies.size());
  std::size_t other_pair = 0, other_status = 0, other_body = 0;
  double dx = 0, dopen = 0;
  for (std::size_t k = 0; k < a.facets.size(); ++k) {
    const auto &fa = a.facets[k], &fb = b.facets[k];
    other_pair += fa.id_i != fb.id_i || fa.id_j != fb.id_j;
    other_status += fa.status != fb.status;
    other_body += fa.body != fb.body;
    for (int c = 0; c < Dim; ++c) dx = std::max(dx, std::abs(fa.centre[c] - fb.centre[c]) / length);
    dopen = std::max(dopen, std::abs(fa.opening - fb.opening) / length);
  }
  if (rank() == 0)
    std::printf("mpi cracks (%s), %d ranks: %zu facets; max |dx|/L %.3e, |d opening|/L %.3e\n",
                what, ranks(), a.facets.size(), dx, dopen);
  CHECK(other_pair == 0);
  CHECK(other_status == 0);
  CHECK(other_body == 0);
  // Positions carry the runs' own differences, below 1e-10 of the scene's size (the spall tests
  // of mpi_flyer_plate); the opening r - r0 likewise.
  CHECK(dx < 1e-9);
  CHECK(dopen < 1e-9);
  // The same facets' measures added in the same order: equal.
  for (std::size_t q = 0; q < a.bodies.size(); ++q) CHECK(b.bodies[q] == a.bodies[q]);
}

}  // namespace cracks_cases

TEST_CASE("MPI: the spalled plate's cracks on N ranks are the one process's", "[mpi]") {
  // small_plate() to its end: the target spalls, and its open and separated springs cross the
  // cuts (which divide the plate's width). Every rank gathers the whole view.
  const auto cfg = small_plate();
  const auto jh1 = material::presets::sic_jh1();
  Simulation<Serial2> one;
  const auto mats = cases::add_flyer_plate_bodies(one, cfg, jh1, jh1);
  cases::run_flyer_plate_in(cfg, one, mats);
  Simulation<Mpi2> many;
  run_decomposed(cfg, jh1, many);
  const auto a = observe::cracks_of(one);
  const auto b = observe::cracks_of(many);
  CHECK(a.bodies.at(1) > 0);  // the target has cracked
  cracks_cases::check_same_cracks(a, b, cfg.width, "spall plate");
  if (ranks() > 1) {
    many.migrate_to([](auto x, auto, int parts) {
      std::vector<int> owner(x.size());
      for (std::size_t g = 0; g < x.size(); ++g) owner[g] = int((7 * g + 1) % std::size_t(parts));
      return owner;
    });
    cracks_cases::check_same_cracks(a, observe::cracks_of(many), cfg.width,
                                    "scattered over the ranks");
  }
}

TEST_CASE("MPI: a half model's cracks with mirror ghosts equal one process", "[mpi]") {
  // The rod impact as a half model: springs to the mirror ghosts of y = 0 are counted once, on
  // the rank that owns their particle.
  const double t_end = 2.0e-6, v = half_velocity;
  Simulation<HalfFlowing2<solver::Serial>> one;
  Simulation<HalfFlowing2<solver::Mpi>> many;
  add_half_impact(one);
  add_half_impact(many);
  many.communication.halo_margin = 0.05 * v * t_end;
  one.run(t_end);
  many.run(t_end);
  const auto a = observe::cracks_of(one);
  CHECK(!a.facets.empty());
  cracks_cases::check_same_cracks(a, observe::cracks_of(many), 8e-3, "half model");
}
