// SPDX-License-Identifier: MIT
// Fragments across the ranks (observe::fragments_of under solver::Mpi) against one process:
// included at the end of mpi_flyer_plate.cpp (one translation unit), whose scenes and helpers it
// uses (small_plate, Spall2, run_decomposed, add_half_impact, rank, ranks).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <shatter/observe/fragments.hpp>

namespace fragments_cases {

using shatter::observe::FragmentSet;
constexpr std::uint32_t none = ~std::uint32_t(0);

// Each fragment's key, the smallest creation id in it, from every rank's owned particles
// (collective).
template <class Sim>
std::vector<std::uint32_t> keys_of(const Sim& sim, const FragmentSet<2>& set) {
  const std::size_t n = set.fragments.size();
  std::vector<std::uint32_t> key(n, none);
  for (std::size_t i = 0; i < sim.owned(); ++i)
    key[set.label[i]] = std::min(key[set.label[i]], sim.particles().id[i]);
  const auto all = sim.communication.gather(key);
  for (std::size_t k = 0; k < all.size(); ++k) key[k % n] = std::min(key[k % n], all[k]);
  return key;
}

// The key of every particle's fragment, indexed by creation id (collective).
template <class Sim>
std::vector<std::uint32_t> key_by_id(const Sim& sim, const FragmentSet<2>& set,
                                     const std::vector<std::uint32_t>& keys, std::size_t total) {
  std::vector<std::uint32_t> mine;
  for (std::size_t i = 0; i < sim.owned(); ++i)
    mine.insert(mine.end(), {sim.particles().id[i], keys[set.label[i]]});
  const auto all = sim.communication.gather(mine);
  std::vector<std::uint32_t> out(total, none);
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) out[all[k]] = all[k + 1];
  return out;
}

// Fragments held by more than one rank (collective).
template <class Sim>
std::size_t spanning(const Sim& sim, const FragmentSet<2>& set) {
  const std::size_t n = set.fragments.size();
  std::vector<std::uint8_t> here(n, 0);
  for (std::size_t i = 0; i < sim.owned(); ++i) here[set.label[i]] = 1;
  const auto all = sim.communication.gather(here);
  std::vector<int> holders(n, 0);
  for (std::size_t k = 0; k < all.size(); ++k) holders[k % n] += all[k];
  return std::size_t(std::count_if(holders.begin(), holders.end(), [](int h) { return h > 1; }));
}

// The decomposed run's fragments `b` of `many` against the one process's `a` of `one`: the same
// fragments (each fragment's particles, by creation id), per-body counts, particle counts,
// masses, centroids and velocities, and the same order. `length` [m] and `speed` [m/s] scale the
// centroid and velocity differences.
template <class One, class Many>
void check_same_fragments(const One& one, const FragmentSet<2>& a, const Many& many,
                          const FragmentSet<2>& b, double length, double speed, const char* what) {
  const std::size_t total = one.owned();
  REQUIRE(many.communication.sum(many.owned()) == total);
  REQUIRE(a.label.size() == one.owned());
  REQUIRE(b.label.size() == many.owned());
  const auto keys_a = keys_of(one, a), keys_b = keys_of(many, b);
  const auto by_id_a = key_by_id(one, a, keys_a, total);
  const auto by_id_b = key_by_id(many, b, keys_b, total);
  std::size_t wrong_labels = 0;
  for (std::size_t id = 0; id < total; ++id) wrong_labels += by_id_a[id] != by_id_b[id];
  CHECK(wrong_labels == 0);
  REQUIRE(b.fragments.size() == a.fragments.size());
  std::vector<std::size_t> per_body_a(2, 0), per_body_b(2, 0);
  for (const auto& f : a.fragments) ++per_body_a.at(f.body);
  for (const auto& f : b.fragments) ++per_body_b.at(f.body);
  CHECK(per_body_b == per_body_a);
  // Fragment q of a against b's fragment of the same key.
  std::vector<std::pair<std::uint32_t, std::size_t>> at_b;
  for (std::size_t q = 0; q < b.fragments.size(); ++q) at_b.emplace_back(keys_b[q], q);
  std::sort(at_b.begin(), at_b.end());
  std::size_t unmatched = 0, other_order = 0, other_particles = 0, other_body = 0;
  double dm = 0, dx = 0, dv = 0;
  for (std::size_t q = 0; q < a.fragments.size(); ++q) {
    const auto it =
        std::lower_bound(at_b.begin(), at_b.end(), std::pair{keys_a[q], std::size_t(0)});
    if (it == at_b.end() || it->first != keys_a[q]) {
      ++unmatched;
      continue;
    }
    const auto &fa = a.fragments[q], &fb = b.fragments[it->second];
    other_particles += fb.particles != fa.particles;
    other_body += fb.body != fa.body;
    dm = std::max(dm, std::abs(fb.mass - fa.mass) / fa.mass);
    dx = std::max(dx, (fb.centroid - fa.centroid).norm() / length);
    dv = std::max(dv, (fb.velocity - fa.velocity).norm() / speed);
    // The same place in the order, unless the masses tie to round-off (then by key, and sums
    // added in another order may swap two equal fragments).
    if (it->second != q) {
      const double m_other = b.fragments[q].mass;
      other_order += std::abs(m_other - fa.mass) > 1e-12 * fa.mass;
    }
  }
  const std::size_t across = spanning(many, b);
  if (rank() == 0)
    std::printf(
        "mpi fragments (%s), %d ranks: %zu fragments (%zu of body 0, %zu of body 1), "
        "heaviest %zu particles; %zu held by more than one rank; max |dm|/m %.3e, |dx|/L %.3e, "
        "|dv|/v %.3e\n",
        what, ranks(), a.fragments.size(), per_body_a[0], per_body_a[1],
        a.fragments.empty() ? std::size_t(0) : a.fragments[0].particles, across, dm, dx, dv);
  CHECK(unmatched == 0);
  CHECK(other_particles == 0);
  CHECK(other_body == 0);
  CHECK(other_order == 0);
  // Masses are the same particles' constant masses added in another order: a few eps.
  CHECK(dm < 1e-12);
  // Centroids and velocities also carry the runs' own differences (round-off amplified by the
  // run's nonlinearity, below 1e-10 of the impact velocity: mpi_flyer_plate's spall tests).
  CHECK(dx < 1e-9);
  CHECK(dv < 1e-9);
  // A fragment that crosses a cut is one fragment: with more than one rank, some are held by
  // several (the flyer and the target's pieces span the width, which the cuts divide).
  if (ranks() > 1) CHECK(across > 0);
}

}  // namespace fragments_cases

TEST_CASE("MPI: the spalled plate's fragments on N ranks are the one process's", "[mpi]") {
  // The spall plate of small_plate() to its end (2.5 us): the target breaks at its mid-plane,
  // into a scab, the rest and single failed particles; the cuts divide the plate's width, so
  // the flyer and the target's pieces cross every cut.
  const auto cfg = small_plate();
  const auto jh1 = material::presets::sic_jh1();
  Simulation<Serial2> one;
  const auto mats = cases::add_flyer_plate_bodies(one, cfg, jh1, jh1);
  const auto r_one = cases::run_flyer_plate_in(cfg, one, mats);
  Simulation<Mpi2> many;
  const auto r_many = run_decomposed(cfg, jh1, many);
  require_same_steps(r_one, r_many);
  const auto a = observe::fragments_of(one);
  const auto b = observe::fragments_of(many);
  // Broken: the flyer, at least two pieces of the target and powder.
  CHECK(a.fragments.size() >= 3);
  CHECK(observe::size_histogram(a, 1).size() > 1);
  fragments_cases::check_same_fragments(one, a, many, b, cfg.width, cfg.velocity, "static halo");
  // Every particle to another rank ((7 g + 1) mod P, g its place in the gathered scene), with
  // its springs: the same fragments from the new cut.
  if (ranks() > 1) {
    many.migrate_to([](auto x, auto, int parts) {
      std::vector<int> owner(x.size());
      for (std::size_t g = 0; g < x.size(); ++g) owner[g] = int((7 * g + 1) % std::size_t(parts));
      return owner;
    });
    const auto c = observe::fragments_of(many);
    fragments_cases::check_same_fragments(one, a, many, c, cfg.width, cfg.velocity,
                                          "scattered over the ranks");
  }
}

TEST_CASE("MPI: a half model's fragments with mirror ghosts and a rebuilt rod equal one process",
          "[mpi]") {
  // The rod impact as a half model (mpi_flyer_plate's HalfFlowing2): the plane y = 0 of symmetry
  // by mirror ghosts, which never join, and the rod's list rebuilt every step, whose entries
  // join its particles across the cuts as the target's springs do. Migrating by travel.
  const double t_end = 2.0e-6, v = half_velocity;
  Simulation<HalfFlowing2<solver::Serial>> one;
  Simulation<HalfFlowing2<solver::Mpi>> many;
  add_half_impact(one);
  add_half_impact(many);
  many.communication.halo_margin = 0.05 * v * t_end;
  one.run(t_end);
  many.run(t_end);
  CHECK(many.step_count() == one.step_count());
  const auto a = observe::fragments_of(one);
  const auto b = observe::fragments_of(many);
  CHECK(observe::size_histogram(a, 1).size() > 0);  // the rod
  CHECK(a.fragments.size() > 2);                    // the target fails under the rod
  fragments_cases::check_same_fragments(one, a, many, b, 8e-3, v, "half model, rod rebuilt");
}
