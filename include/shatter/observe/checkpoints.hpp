// SPDX-License-Identifier: MIT
#pragma once
// Checkpoints during a run and the restart from one (io/checkpoint.hpp holds the file format).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "shatter/core/error.hpp"
#include "shatter/io/checkpoint.hpp"
#include "shatter/observe/global.hpp"

namespace shatter::observe {

/// \brief When and where a run writes checkpoints, and the one it continues from.
struct CheckpointPlan {
  std::string dir = ".";  ///< folder of checkpoint-<step>.bin
  /// Simulated time between checkpoints [s]: one at the first step at or after each multiple;
  /// 0 writes none on a schedule.
  double every = 0;
  /// A checkpoint also when a stop is requested (SIGINT, SIGTERM: request_stop()), after the
  /// step the run stops at, so a stopped run continues from where it stopped.
  bool on_stop = true;
  /// The newest checkpoints this run keeps; older ones it wrote are removed (0 keeps all).
  std::size_t keep = 2;
  std::string restart;  ///< a checkpoint to continue from (empty: start at t = 0)
  std::string meta;     ///< text stored in every checkpoint (the examples: the run's scene)
};

/// \brief Writes checkpoints as `plan` says and, with plan.restart set, restores the run from
/// one before its first step. Pass it to Simulation::run with the other observers: the driver
/// calls resume() before on_start and after_step() after every observer's on_step, and both see
/// every observer of the run, so each checkpoint holds every history (observers with
/// serialize(); one without is started afresh on a restart, e.g. observe::Progress).
///
/// A restart needs the same scene, scheme and observers (in the same order) as the run that
/// wrote the checkpoint; the run then continues bit for bit as the one that wrote it would have
/// (tests/observe, and the examples' restart tests). Outputs the observers wrote before the
/// checkpoint (VTK snapshots) are not rewritten: restart into the same folder for the whole
/// series.
class Checkpoints {
 public:
  explicit Checkpoints(CheckpointPlan plan) : plan_(std::move(plan)) {
    require(plan_.every >= 0 && std::isfinite(plan_.every), "Checkpoints", "interval", plan_.every,
            "[0, inf)", "s");
  }

  template <class Sim>
  void on_step(const Sim&) {}

  template <class Sim, class... Obs>
  bool resume(Sim& sim, Obs&... obs) {
    // Its files are named by step alone, so ranks would write over one another (a decomposed
    // run writes one file a rank with io::write_checkpoint; solver/mpi.hpp).
    if (ranks_of(sim) > 1)
      require(plan_.every == 0 && plan_.restart.empty(), "Checkpoints",
              "a checkpoint schedule or restart under MPI ranks", double(ranks_of(sim)),
              "none (one file a rank: io::write_checkpoint / read_checkpoint)");
    multi_ = ranks_of(sim) > 1;
    set_next(double(sim.time()));
    if (plan_.restart.empty()) return false;
    resumed_ = io::read_checkpoint(plan_.restart, sim, obs...);
    set_next(double(sim.time()));
    return true;
  }

  template <class Sim, class... Obs>
  void after_step(Sim& sim, Obs&... obs) {
    const double t = double(sim.time());
    const bool due = plan_.every > 0 && t >= next_ * (1 - 1e-12);
    if (!due && !(plan_.on_stop && !multi_ && stop_requested())) return;
    const std::string path = fmt::format("{}/checkpoint-{:08d}.bin", plan_.dir, sim.step_count());
    const auto t0 = std::chrono::steady_clock::now();
    bytes_ = io::write_checkpoint(path, sim, plan_.meta, obs...);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    written_.push_back(path);
    ++count_;
    if (plan_.keep > 0)
      while (written_.size() > plan_.keep) {
        std::remove(written_.front().c_str());
        written_.pop_front();
      }
    if (due) set_next(t);
  }

  /// The checkpoints this run wrote and still keeps, oldest first.
  const std::deque<std::string>& kept() const { return written_; }
  /// How many checkpoints this run wrote.
  std::size_t written() const { return count_; }
  /// The size of the last one [bytes].
  std::uint64_t last_bytes() const { return bytes_; }
  /// Wall time spent writing checkpoints [s].
  double seconds() const { return seconds_; }
  /// The checkpoint the run continued from, if it did.
  const std::optional<io::CheckpointInfo>& resumed_from() const { return resumed_; }

 private:
  void set_next(double t) {
    next_ = plan_.every > 0 ? (std::floor(t / plan_.every * (1 + 1e-12)) + 1) * plan_.every
                            : std::numeric_limits<double>::infinity();
  }
  CheckpointPlan plan_;
  double next_ = std::numeric_limits<double>::infinity();
  std::deque<std::string> written_;
  std::size_t count_ = 0;
  std::uint64_t bytes_ = 0;
  double seconds_ = 0;
  std::optional<io::CheckpointInfo> resumed_;
  bool multi_ = false;  // a run over several MPI ranks: no checkpoint on a stop request
};

}  // namespace shatter::observe
