// SPDX-License-Identifier: MIT
#pragma once
// What every stress scene shares (tests/stress/stress_scenes.hpp): the pair monitor (closest
// approach of two particles, fastest particle), the clamp of held particles, the outcome of a
// run and its energy closure. SI units.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <shatter/bond/pseudo_spring.hpp>
#include <shatter/bond/rules.hpp>
#include <shatter/core/error.hpp>
#include <shatter/kernel/cubic_spline.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/neighbour/cell_list.hpp>
#include <shatter/observe/energies.hpp>
#include <shatter/scene/body.hpp>
#include <shatter/scene/shape.hpp>
#include <shatter/solver/simulation.hpp>

namespace stress {

using namespace shatter;

/// \brief Closest approach of two particles and the fastest particle, sampled every `interval`
/// steps (and at start and end) over the owned particles: pairs in one body (tensile clumping)
/// and in different bodies (contact) apart. Pairs are found by the solver's cell list
/// (neighbour::CellList) within 1.5 spacings, so distances above 1.5 spacings read as 1.5
/// spacings.
template <int Dim>
class PairMonitor {
 public:
  PairMonitor(double spacing, std::size_t interval = 10)
      : s_(spacing), interval_(interval ? interval : 1) {}

  template <class Sim>
  void on_start(const Sim& sim) {
    sample(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (sim.step_count() % interval_ == 0) sample(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    sample(sim);
  }

  /// Smallest distance between two particles of one body over the run [m].
  double min_same() const { return min_same_; }
  /// Smallest distance between particles of different bodies over the run [m].
  double min_other() const { return min_other_; }
  /// Largest particle speed over the run [m/s].
  double max_speed() const { return max_speed_; }
  /// Per sample: time [s], closest same-body and other-body pair [m].
  const std::vector<double>& time() const { return t_; }
  const std::vector<double>& same() const { return same_; }
  const std::vector<double>& other() const { return other_; }

 private:
  template <class Sim>
  void sample(const Sim& sim) {
    const auto& ps = sim.particles();
    const std::size_t n = sim.owned();
    const double cell = 1.5 * s_;
    double vmax = 0;
    for (std::size_t i = 0; i < n; ++i) vmax = std::max(vmax, double(ps.v[i].norm()));
    const std::span<const Vec<Dim, double>> x(ps.x.data(), n);
    grid_.build(x, cell);
    double same = cell, other = cell;
    auto any = [](std::uint32_t, std::uint32_t, double) { return true; };
    for (std::size_t i = 0; i < n; ++i)
      grid_.visit(x, i, cell * cell, any, [&](std::uint32_t j) {
        if (j <= i) return;
        const double d = double((ps.x[i] - ps.x[j]).norm());
        if (ps.body[i] == ps.body[j])
          same = std::min(same, d);
        else
          other = std::min(other, d);
      });
    t_.push_back(double(sim.time()));
    same_.push_back(same);
    other_.push_back(other);
    min_same_ = std::min(min_same_, same);
    min_other_ = std::min(min_other_, other);
    max_speed_ = std::max(max_speed_, vmax);
  }

  double s_;
  std::size_t interval_;
  neighbour::CellList<Dim, double> grid_;
  double min_same_ = std::numeric_limits<double>::infinity();
  double min_other_ = std::numeric_limits<double>::infinity();
  double max_speed_ = 0;
  std::vector<double> t_, same_, other_;
};

/// \brief A clamp: the particles that lie at x < x_below when the first forces are evaluated
/// have their acceleration set to zero after every other force, so a clamp that starts at rest
/// stays at rest exactly (its velocity is held at zero, it never moves). It still takes part in
/// every pair sum, so the free particles next to it see a solid root. Held particles do no
/// work (v = 0), so the energy of the rest closes as without the clamp; energy() and work()
/// are 0. Particles are found by their creation id, so re-sorting does not lose them.
template <int Dim>
class Clamp {
 public:
  static constexpr bool enabled = true;
  static constexpr const char* name = "clamp (held particles)";
  double x_below = 0;  ///< [m]

  double add_forces(Particles<Dim, double>& ps, std::span<const double>, double) {
    if (held_.empty()) {
      std::uint32_t idmax = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) idmax = std::max(idmax, ps.id[i]);
      held_.assign(idmax + 1, 0);
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.x[i][0] < x_below) held_[ps.id[i]] = 1;
    }
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.id[i] < held_.size() && held_[ps.id[i]]) ps.a[i].setZero();
    return std::numeric_limits<double>::infinity();
  }
  double energy(const Particles<Dim, double>&, std::span<const double>) const { return 0.0; }
  double work() const { return 0.0; }
  std::size_t held() const { return std::size_t(std::count(held_.begin(), held_.end(), 1)); }

 private:
  std::vector<std::uint8_t> held_;
};

/// What every stress run reports (one row of the table).
struct Outcome {
  std::string status = "completed";  ///< "completed" or "failed" (health check)
  std::string stopped;               ///< the health check's message when failed
  std::size_t particles = 0, steps = 0;
  double energy_closure = 0;  ///< max |E(t) - E(0)| / E(0), E = kinetic + internal + contact
  double min_same = 0;        ///< closest pair in one body / spacing, over the run [-]
  double min_other = 0;       ///< closest pair of different bodies / spacing [-]
  double max_speed = 0;       ///< fastest particle / impact (or initial peak) speed [-]
  double wall_s = 0;
  bool healthy() const { return status == "completed"; }
};

/// Largest relative departure of the total energy from its first value (no boundary work in
/// these scenes; a held clamp does none).
inline double closure(const std::vector<observe::EnergyRecord>& rows) {
  double worst = 0;
  for (const auto& e : rows)
    worst = std::max(worst, std::abs(e.total() - e.boundary_work - rows.front().total()));
  return rows.empty() || rows.front().total() == 0 ? 0.0 : worst / std::abs(rows.front().total());
}

}  // namespace stress
