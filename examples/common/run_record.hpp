// SPDX-License-Identifier: MIT
#pragma once
// run.json: the record every example writes into each output folder before it runs, so that
// the folder says what produced it. Keys:
//
// clang-format off
// | key | what |
// |---|---|
// | `program` | the program's file name (argv[0] without its folder) |
// | `shatter_version` | the library version (shatter/version.hpp) |
// | `git_commit` | the checkout's HEAD when CMake configured the build, or "unknown" |
// | `git_dirty_at_configure` | tracked files were modified then: true, false, or null (unknown) |
// | `compiler`, `build_type`, `cxx_flags`, `native` | the build (build_info.hpp) |
// | `command_line` | argv, every argument as given |
// | `working_directory`, `output_directory` | absolute paths |
// | `date_utc` | when the run started, ISO 8601, e.g. "2026-12-17T18:09:09Z" |
// | `host`, `cores`, `threads` | the machine's name and cores, and the OpenMP threads the run uses |
// | `options` | every command-line option with the value the program runs with (given, default, or resolved after parsing, e.g. a viscosity that depends on the material): numbers, booleans for flags, text; keyed by the long name without dashes |
// | `scene_file` | the scene file given with --scene (absolute), or null |
// | `config` | what the program adds about this folder's run (e.g. which backing), or {} |
// clang-format on
//
// Programs with scene files (common/scene_file.hpp) also write scene.json beside it: the run as a
// scene, every option at the value the program runs with, which --scene or shatter_run replays.
//
// Defaults added with cases::option (common/options.hpp) are written exactly (the shortest text
// that reads back to the same double); others as CLI11 prints them (six significant digits).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <shatter/core/parallel.hpp>
#include <shatter/io/json.hpp>
#include <shatter/version.hpp>

#include "common/build_info.hpp"
#include "common/scene_file.hpp"

namespace cases {

/// \brief Now, UTC, ISO 8601 to the second: "2026-12-17T18:09:09Z".
inline std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

namespace detail {
/// Sets `key` to `text`: a number if the option takes numbers and the text is one, else text.
inline void set_value(shatter::io::JsonObject& o, const std::string& key, const std::string& text,
                      bool numeric) {
  double v = 0;
  if (numeric && as_number(text, v))
    o.set(key, v);
  else
    o.set(key, text);
}
}  // namespace detail

/// \brief Every option of `app` (not --help) with the value the program holds now, after
/// parsing and after the program resolved its own defaults: for an option given on the command
/// line the text as given; for the others the bound variable's current value (CLI11 prints it).
/// Flags are booleans; options whose type is a number are numbers; lists ("[a,b]") arrays.
inline shatter::io::JsonObject options_json(CLI::App& app) {
  shatter::io::JsonObject o;
  for (CLI::Option* opt : app.get_options()) {
    if (opt == app.get_help_ptr() || opt == app.get_help_all_ptr()) continue;
    const std::string key = opt->get_single_name();
    if (opt->get_expected_max() == 0) {  // a flag: given or not
      o.set(key, opt->count() > 0);
      continue;
    }
    const std::string type = opt->get_type_name();
    const bool numeric =
        type.rfind("FLOAT", 0) == 0 || type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
    std::vector<std::string> values;
    if (opt->count() > 0) {
      values = opt->results();
    } else {
      opt->capture_default_str();  // the bound variable's value now
      std::string text = opt->get_default_str();
      if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
        text = text.substr(1, text.size() - 2);
        for (std::size_t at = 0; !text.empty();) {
          const std::size_t comma = text.find(',', at);
          values.push_back(text.substr(at, comma - at));
          if (comma == std::string::npos) break;
          at = comma + 1;
        }
      } else if (!text.empty()) {
        values.push_back(text);
      }
    }
    if (values.empty()) {
      o.set_null(key);
    } else if (values.size() == 1 && opt->get_items_expected_max() <= 1) {
      detail::set_value(o, key, values.front(), numeric);
    } else {
      std::vector<double> numbers;
      double v = 0;
      for (const auto& text : values)
        if (numeric && detail::as_number(text, v)) numbers.push_back(v);
      if (numbers.size() == values.size())
        o.set(key, numbers);
      else
        o.set(key, values);
    }
  }
  return o;
}

/// \brief Writes DIR/run.json (atomically) for a run of the program whose command line `app`
/// parsed from argc/argv; call it after the thread count is set and before the run starts.
/// `config`: what the program adds about this folder's run.
inline void write_run_json(const std::string& dir, CLI::App& app, int argc, char** argv,
                           const shatter::io::JsonObject& config = {}) {
  namespace fs = std::filesystem;
  const BuildInfo& b = build_info();
  std::vector<std::string> args(argv, argv + argc);
  shatter::io::JsonObject r;
  r.set("program", argc > 0 ? fs::path(argv[0]).filename().string() : std::string("unknown"))
      .set("shatter_version", std::string(shatter::version_string))
      .set("git_commit", std::string(b.git_commit));
  if (b.git_dirty < 0)
    r.set_null("git_dirty_at_configure");
  else
    r.set("git_dirty_at_configure", b.git_dirty == 1);
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  r.set("compiler", std::string(b.compiler))
      .set("build_type", std::string(b.build_type))
      .set("cxx_flags", std::string(b.cxx_flags))
      .set("native", b.native)
      .set("command_line", args)
      .set("working_directory", fs::current_path().string())
      .set("output_directory", fs::absolute(dir).lexically_normal().string())
      .set("date_utc", utc_now())
      .set("host", std::string(host))
      .set("cores", int(std::max(1u, std::thread::hardware_concurrency())))
      .set("threads", shatter::thread_count())
      .set("options", options_json(app));
  if (const auto scene = scene_path(app))
    r.set("scene_file", *scene);
  else
    r.set_null("scene_file");
  r.set("config", config);
  r.write((fs::path(dir) / "run.json").string());
  if (std::dynamic_pointer_cast<SceneFile>(app.get_config_formatter()))
    write_effective_scene(dir, app);
}

}  // namespace cases
