// SPDX-License-Identifier: MIT
#pragma once
// Wall time per phase of the step (solver/step.hpp), for the runs a user times: which phase a
// scene spends its time in, without a profiler. Off by default, where it costs one branch a
// phase; on (Simulation::enable_profile), two reads of the steady clock a phase, ~50 ns against
// steps of a millisecond and more.
#include <array>
#include <chrono>
#include <cstddef>

namespace shatter::solver {

/// \brief Wall time [s] of each phase of the step, summed over the steps taken while it was on.
/// The phases are those of step() in order; "old stress power" is the third pair pass, "material"
/// is pass 1 fused with the material update, "forces" is pass 2 (with the hourglass term).
struct PhaseProfile {
  enum Phase : int {
    kick,
    exchange,
    old_stress_power,
    drift,
    neighbours,
    bonds,
    material,
    refresh,
    forces,
    spectrum,
    contact,
    boundaries,
    time_step,
    health,
    count
  };
  static constexpr std::array<const char*, count> names = {
      "kick",    "exchange",   "old_stress_power", "drift",  "neighbours",
      "bonds",   "material",   "refresh",          "forces", "dissipation_spectrum",
      "contact", "boundaries", "time_step",        "health"};
  std::array<double, count> seconds{};  ///< [s]
  std::size_t steps = 0;

  /// Sum over the phases [s].
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
};

namespace detail {
/// Runs f, adding its wall time to phase p of `profile` when there is one.
template <class F>
inline void timed(PhaseProfile* profile, PhaseProfile::Phase p, F&& f) {
  if (!profile) {
    f();
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  f();
  profile->seconds[p] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace detail

}  // namespace shatter::solver
