// SPDX-License-Identifier: MIT
#pragma once
// The examples' checkpoint options: --checkpoint-every, --checkpoint-keep and --restart, the
// check that a restart runs the scene its checkpoint was written for, and the summary's record.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

#include <shatter/core/error.hpp>
#include <shatter/io/json.hpp>
#include <shatter/observe/checkpoints.hpp>
#include <shatter/observe/output.hpp>

#include "common/options.hpp"

namespace cases {

/// \brief What the command line says about checkpoints.
struct CheckpointOptions {
  double every = 0;  ///< [s] of simulated time; 0: none on a schedule
  long keep = 2;
  std::string restart;
};

/// \brief Adds --checkpoint-every, --checkpoint-keep and --restart (run choices: a scene may not
/// hold them, scene_file.hpp).
inline void add_checkpoint_options(CLI::App& app, CheckpointOptions& c) {
  app.add_option("--checkpoint-every", c.every,
                 "Write OUT/checkpoint-<step>.bin every this much simulated time, and one when "
                 "the run is stopped by SIGINT or SIGTERM [s] [default: none]")
      ->check(real_in(0.0, 1e-2, true, "s"));
  app.add_option("--checkpoint-keep", c.keep,
                 "The newest checkpoints a run keeps; older ones it wrote are removed (0: all)")
      ->check(whole_in(0, 1000000))
      ->default_str("2");
  app.add_option("--restart", c.restart,
                 "Continue from this checkpoint, or from the newest checkpoint-<step>.bin in this "
                 "folder: the same options as the run that wrote it (its scene.json), the end "
                 "time may differ")
      ->check(CLI::ExistingPath);
}

namespace detail {
/// The checkpoint `path` names (a decomposed run's rank file names its checkpoint,
/// observe::checkpoint_of_file), or the checkpoint-<step>.bin of the highest step in the folder
/// `path` (one file, or one file a rank).
inline std::string newest_checkpoint(const std::string& path) {
  if (!std::filesystem::is_directory(path)) return shatter::observe::checkpoint_of_file(path);
  std::string best;
  for (const auto& e : std::filesystem::directory_iterator(path)) {
    const std::string name = shatter::observe::checkpoint_of_file(e.path().filename().string());
    if (name.starts_with("checkpoint-") && name.ends_with(".bin") && e.is_regular_file() &&
        (best.empty() || std::pair(name.size(), name) >
                             std::pair(std::filesystem::path(best).filename().string().size(),
                                       std::filesystem::path(best).filename().string())))
      best = (e.path().parent_path() / name).string();
  }
  if (best.empty())
    throw shatter::ParameterError(
        fmt::format("--restart {}: the folder holds no checkpoint-<step>.bin", path));
  return best;
}

inline nlohmann::json scene_options(const std::string& text, const std::string& what) {
  try {
    const auto j = nlohmann::json::parse(text, nullptr, true, true);
    if (j.is_object() && j.contains("options") && j["options"].is_object()) return j["options"];
  } catch (const nlohmann::json::parse_error&) {
  }
  throw shatter::ParameterError(
      fmt::format("{} holds no scene (a checkpoint of another program?)", what));
}
}  // namespace detail

/// \brief The checkpoint plan of a run of `app` writing into `dir` that ends at `end_time` [s].
/// With --restart the checkpoint is read first (version, checksum) and the run's options are
/// compared with the scene it stores: any difference but --end-time is refused by name, as is
/// an end time at or before the checkpoint's time, before any work is done. Options named in
/// `may_differ` are not compared (the conoid's --backing: "both" wrote the checkpoint, one
/// backing continues it; the scene description in the checkpoint still has to match). A run over
/// `ranks` MPI ranks reads rank `rank`'s file of the checkpoint (observe::rank_file), and
/// restarts on as many ranks as wrote it.
inline shatter::observe::CheckpointPlan checkpoint_plan(
    const CheckpointOptions& c, const std::string& dir, CLI::App& app, double end_time,
    const char* who, std::initializer_list<std::string_view> may_differ = {}, int rank = 0,
    int ranks = 1) {
  shatter::observe::CheckpointPlan plan;
  plan.dir = dir;
  plan.every = c.every;
  plan.keep = std::size_t(c.keep);
  plan.restart = c.restart.empty() ? c.restart : detail::newest_checkpoint(c.restart);
  plan.on_stop = c.every > 0 || !c.restart.empty();
  plan.meta = app.config_to_str(true, true);
  if (c.restart.empty()) return plan;
  const std::string file = shatter::observe::rank_file(plan.restart, rank, ranks);
  if (!std::filesystem::is_regular_file(file))
    throw shatter::ParameterError(fmt::format(
        "--restart {}: no file '{}' for rank {} of {} (a checkpoint restarts on as many MPI "
        "ranks as wrote it: one file a rank, checkpoint-<step>.rank<q>-of-<n>.bin)",
        c.restart, file, rank, ranks));
  const auto info = shatter::io::read_checkpoint_info(file);
  const auto was = detail::scene_options(info.meta, fmt::format("checkpoint '{}'", plan.restart));
  const auto now = detail::scene_options(plan.meta, "this run");
  std::string diff;
  for (const auto& [key, v] : now.items()) {
    if (key == "end-time" ||
        std::find(may_differ.begin(), may_differ.end(), key) != may_differ.end())
      continue;
    const std::string a = was.contains(key) ? was[key].dump() : "(absent)";
    if (a != v.dump())
      diff += fmt::format("\n  --{}: {} in the checkpoint, {} now", key, a, v.dump());
  }
  for (const auto& [key, v] : was.items())
    if (!now.contains(key) &&
        std::find(may_differ.begin(), may_differ.end(), key) == may_differ.end())
      diff += fmt::format("\n  --{}: {} in the checkpoint, absent now", key, v.dump());
  if (!diff.empty())
    throw shatter::ParameterError(fmt::format(
        "--restart {}: the checkpoint was written with other options (only --end-time may "
        "differ; its run's scene.json holds them, give it with --scene):{}",
        plan.restart, diff));
  if (!(end_time > info.time * (1 + 1e-12)))
    throw shatter::ParameterError(fmt::format(
        "--restart {}: the checkpoint is at t = {:.6e} s (step {}), not before --end-time {:g} s: "
        "nothing to continue",
        plan.restart, info.time, info.step, end_time));
  if (rank == 0)
    fmt::print("{}: continuing from {} (step {}, t = {:.6e} s, written by shatter {}{})\n", who,
               plan.restart, info.step, info.time, info.library_version,
               ranks > 1 ? fmt::format(", one file a rank of {}", ranks) : std::string());
  return plan;
}

/// \brief The summary's "recovery" record: what the run continued from, the checkpoints it
/// wrote, and the last VTK frame and checkpoint of a state that passed the health check (the
/// newest checkpoint is one: checkpoints are written between steps). After a health failure
/// they say where to look and where to continue from.
inline shatter::io::JsonObject recovery_json(const shatter::observe::Checkpoints& ck,
                                             const shatter::observe::VtkSnapshots& vtk) {
  shatter::io::JsonObject o;
  if (const auto& r = ck.resumed_from()) {
    o.set("restarted_from", r->path).set("restart_step", std::size_t(r->step));
    o.set("restart_time_s", r->time);
  } else {
    o.set_null("restarted_from");
  }
  std::vector<std::string> kept(ck.kept().begin(), ck.kept().end());
  o.set("checkpoints_written", ck.written())
      .set("checkpoints_kept", kept)
      .set("checkpoint_bytes", std::size_t(ck.last_bytes()))
      .set("checkpoint_write_s", ck.seconds());
  if (kept.empty())
    o.set_null("last_good_checkpoint");
  else
    o.set("last_good_checkpoint", kept.back());
  if (vtk.last_good().empty())
    o.set_null("last_good_snapshot");
  else
    o.set("last_good_snapshot", vtk.last_good());
  return o;
}

}  // namespace cases
