// SPDX-License-Identifier: MIT
// libFuzzer target (tests/fuzz/run.sh builds and runs it with clang): the readers of what a user
// types or writes. The first byte picks the reader, the rest is its input:
//   0: a scene file (cases::SceneFile::from_config, as --scene reads it);
//   1: an inline material ("{...}", cases::visit_material, as a material option reads it);
//   2: a command line, one argument per line (CLI11 with the examples' validators).
// A reader may refuse its input only with the error a user sees (CLI::ParseError for the command
// line and the scene, shatter::Error for a material); any other exception, a crash, a hang or a
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "common/material_file.hpp"
#include "common/options.hpp"
#include "common/scene_file.hpp"

namespace {

/// A command line like the impact examples': numbers with units and ranges, whole numbers, an
/// on/off choice, a time list and a material reference.
struct Program {
  CLI::App app{"fuzz"};
  double velocity = 715, spacing = 1e-3, strength = 483e6, h_ratio = 1.5;
  int threads = 0;
  std::string half = "on", snapshots = "2e-6,12e-6", material = "sic-jh1", out = "out";
  explicit Program(bool scenes) {
    cases::option(app, "--velocity", velocity, "Impact velocity [m/s]")
        ->check(cases::positive("m/s"));
    cases::option(app, "--spacing", spacing, "Particle spacing [m]")->check(cases::positive("m"));
    cases::option(app, "--interface-strength", strength, "Interface strength [Pa]")
        ->check(cases::non_negative("Pa"));
    cases::option(app, "--h-ratio", h_ratio, "Smoothing length / spacing")
        ->check(cases::in_range(1.0, 3.0));
    cases::option(app, "--threads", threads, "OpenMP threads")->check(cases::threads_option());
    cases::option(app, "--half", half, "Half model")->check(CLI::IsMember({"on", "off"}));
    cases::option(app, "--snapshots", snapshots, "Snapshot times [s]");
    cases::option(app, "--tile-material", material, "Material")->check(cases::material_option());
    cases::option(app, "--out", out, "Output directory")->check(cases::given());
    if (scenes) cases::add_scene_options(app, "conoid");
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0: {  // a scene file
      Program p(true);
      std::istringstream in(text);
      try {
        (void)p.app.get_config_formatter()->from_config(in);
      } catch (const CLI::ParseError&) {
      }
      break;
    }
    case 1: {  // an inline material (a file path or a preset name would read other files)
      if (text.empty() || text.front() != '{') break;
      try {
        cases::visit_material(text, [](const auto&) {});
      } catch (const shatter::Error&) {
      }
      break;
    }
    default: {  // a command line
      Program p(false);
      std::vector<std::string> args{"fuzz"};
      std::stringstream lines(text);
      for (std::string a; std::getline(lines, a, '\n');) args.push_back(a);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      try {
        p.app.parse(int(argv.size()), argv.data());
        if (p.snapshots.size() < 1000) (void)cases::parse_times(p.snapshots, "fuzz");
      } catch (const CLI::ParseError&) {
      } catch (const shatter::Error&) {
      }
      break;
    }
  }
  return 0;
}
