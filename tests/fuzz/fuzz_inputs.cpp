// SPDX-License-Identifier: MIT
// libFuzzer target (tests/fuzz/run.sh builds and runs it with clang): the readers of what a user
// types or writes. The first byte picks the reader, the rest is its input:
//   0: a scene file (cases::SceneFile::from_config, as --scene reads it);
//   1: an inline material ("{...}", cases::visit_material, as a material option reads it);
//   2: a command line, one argument per line (CLI11 with the examples' validators);
//   3: a checkpoint's state (Simulation::serialize and an observer's, archive::Reader): a valid
//      state of a small brittle scene (JH-1, pseudo-springs, contact) with the input spliced in
//      (two bytes of offset, one of how: overwrite or cut there, then the bytes), read into a
//      fresh scene, which then takes two steps if the read succeeds. The file's checksum is
//      not in the way: this is what a checkpoint with a valid checksum but foreign or damaged
//      content would do.
// A reader may refuse its input only with the error a user sees (CLI::ParseError for the command
// line and the scene, shatter::Error for a material or a checkpoint); any other exception, a
// crash, a hang or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <shatter/bond/rules.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/observe/energies.hpp>
#include <shatter/scene/body.hpp>
#include <shatter/solver/simulation.hpp>

#include "common/material_file.hpp"
#include "common/options.hpp"
#include "common/scene_file.hpp"

namespace {

struct Brittle : shatter::SchemeDefaults<2> {
  using Contact = shatter::contact::PenaltyContact;
  using Bonds = shatter::bond::PseudoSpring<shatter::bond::MeanDamage>;
  using Materials =
      shatter::material::Set<shatter::material::JH1<shatter::material::Polynomial<double>>>;
};

/// A SiC flyer (6 x 3 particles) on a target (6 x 6) at 2000 m/s, before initialise().
shatter::Simulation<Brittle> small_scene() {
  using V = shatter::Vec<2, double>;
  const double s = 1e-3;
  shatter::Simulation<Brittle> sim;
  const auto jh1 = shatter::material::presets::sic_jh1();
  sim.add_body(shatter::scene::box_body<2>("flyer", V(-3 * s, 0), V(0, 6 * s), s, V(2000, 0)), jh1);
  sim.add_body(shatter::scene::box_body<2>("target", V(0, 0), V(6 * s, 6 * s), s), jh1);
  return sim;
}

/// The scene's state after 20 steps, with an energy tally's, as a checkpoint holds them.
const std::vector<unsigned char>& valid_state() {
  static const std::vector<unsigned char> bytes = [] {
    std::vector<unsigned char> b;
    auto sink = [&](const void* p, std::size_t n) {
      b.insert(b.end(), static_cast<const unsigned char*>(p),
               static_cast<const unsigned char*>(p) + n);
    };
    auto sim = small_scene();
    shatter::observe::EnergyTally<2> tally(5);
    sim.run(20 * 1e-8, tally);
    shatter::archive::Writer<decltype(sink)> w(sink);
    sim.serialize(w);
    tally.serialize(w);
    return b;
  }();
  return bytes;
}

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
  switch (data[0] % 4) {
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
    case 3: {  // a checkpoint's state with the input spliced in
      std::vector<unsigned char> state = valid_state();
      if (text.size() >= 3) {
        const std::size_t at =
            (std::uint8_t(text[0]) | std::size_t(std::uint8_t(text[1])) << 8) % (state.size() + 1);
        if (text[2] & 1)
          state.resize(at);
        else
          for (std::size_t k = 3; k < text.size() && at + k - 3 < state.size(); ++k)
            state[at + k - 3] = std::uint8_t(text[k]);
      }
      auto sim = small_scene();
      shatter::observe::EnergyTally<2> tally(5);
      try {
        shatter::archive::Reader r(state, "fuzz");
        sim.serialize(r);
        tally.serialize(r);
        r.expect_end();
        sim.step();
        sim.step();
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
