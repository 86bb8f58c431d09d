// SPDX-License-Identifier: MIT
// The stability stress table (issue 15, item 1): every scene of tests/stress/stress_scenes.hpp
// at three resolutions, the flyer plate at four velocities, elastic and with failure, and the
// jittered lattice; one row per run with the energy closure, the closest pair over the run, the
// fastest particle and the health-check verdict, and a note with what the scene checks (period,
// bounce, L1 against the exact pulse). --csv writes the rows; --smoke runs one small case of
// each scene (the CTest smoke test). The example programs' own scenes at three spacings are
// bench/scripts/stress_examples.py. Run single-threaded for comparable timings
// (OMP_NUM_THREADS=1); no figure here depends on the thread count.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <shatter/io/csv.hpp>

#include "stress_scenes.hpp"

namespace {

struct Row {
  std::string scene, resolution;
  double velocity = 0;
  stress::Outcome o;
  std::string note;
  bool pass = true;  ///< the scene's own criteria (see note)
};

std::vector<Row> rows;

std::string fmt_ratio(double x) {
  return std::isfinite(x) ? fmt::format("{:.3f}", x) : "-";
}

void print_row(const Row& r) {
  fmt::print("| {} | {} | {:g} | {} | {:.2e} | {} / {} | {:.3f} | {} | {} | {} |\n", r.scene,
             r.resolution, r.velocity, r.o.steps, r.o.energy_closure, fmt_ratio(r.o.min_same),
             fmt_ratio(r.o.min_other), r.o.max_speed,
             r.o.healthy() ? "ok" : "FAILED: " + r.o.stopped, r.note,
             r.pass ? fmt::format("pass ({:.1f} s)", r.o.wall_s)
                    : fmt::format("FAIL ({:.1f} s)", r.o.wall_s));
  std::fflush(stdout);
  rows.push_back(r);
}

void header() {
  fmt::print(
      "| scene | resolution | velocity [m/s] | steps | energy closure | min pair / spacing (same "
      "body / other body) | max abs(v) / impact velocity | health check | checks | verdict (wall, "
      "1 thread) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

template <class S>
void rings(double spacing, const std::string& res, const std::string& label, double end_time) {
  stress::RingsConfig cfg;
  cfg.spacing = spacing;
  cfg.end_time = end_time;
  const auto r = stress::run_rings<S>(cfg);
  Row row{label,   fmt::format("{} ({:g} mm, {} particles)", res, spacing * 1e3, r.particles),
          r.speed, r,
          "",      true};
  const bool bounced = r.v_left < 0 && r.v_right > 0 && r.gap_end > 1.0;
  row.note = fmt::format(
      "end: ring velocities {:+.1f} / {:+.1f} m/s, gap {:.2f} s, last contact {:.1f} us, pieces "
      "{} / {}, closest same-ring pair at the end {:.3f} s",
      r.v_left, r.v_right, r.gap_end, r.contact_end * 1e6, r.pieces_left, r.pieces_right,
      r.min_same_end);
  row.pass = r.healthy() && bounced && r.pieces_left == 1 && r.pieces_right == 1 &&
             r.min_same > 0.5 && r.energy_closure < 0.01;
  print_row(row);
}

template <class S>
void plate(const std::string& label, double spacing, const std::string& res, double vf,
           double end_time) {
  stress::PlateConfig cfg;
  cfg.spacing = spacing;
  cfg.vf = vf;
  cfg.end_time = end_time;
  const auto r = stress::run_plate<S>(cfg);
  Row row{
      fmt::format("oscillating plate, {}, V_f {:g}", label, vf),
      fmt::format("{} ({:g} mm, {} particles, {} held)", res, spacing * 1e3, r.particles, r.held),
      r.tip_speed,
      r,
      "",
      true};
  const double err = r.period / r.theory_period - 1;
  row.note = fmt::format(
      "period {:.4f} s vs {:.4f} s ({:+.1f}%) over {:.1f} periods; peak {:.1f} -> {:.1f} mm, "
      "{:.3f} per period",
      r.period, r.theory_period, 100 * err, r.periods, r.first_amplitude * 1e3,
      r.last_amplitude * 1e3, r.decay_per_period);
  row.pass = r.healthy() && std::abs(err) < 0.05 && r.periods >= 3 && r.energy_closure < 0.01;
  print_row(row);
}

template <class S, class Model>
stress::FlyerOutcome flyer(const std::string& scene, const Model& model, double v, double spacing,
                           const std::string& res, bool failure,
                           const stress::FlyerOptions& opt = {}, double ref_l1 = -1) {
  cases::FlyerPlateConfig cfg;
  cfg.velocity = v;
  cfg.spacing = spacing;
  cfg.h_ratio = 1.5;  // as examples/flyer_plate
  const auto r = stress::run_flyer<S>(cfg, model, opt);
  Row row{scene, fmt::format("{} ({:.4g} mm, {} particles)", res, spacing * 1e3, r.particles),
          v,     r,
          "",    true};
  row.note = fmt::format("L1 vs exact elastic pulse {:.3f}, arrival {:.3f} us (exact {:.3f})", r.l1,
                         r.arrival * 1e6, r.exact_arrival * 1e6);
  if (failure) row.note += fmt::format(", broken springs {}", r.broken_springs);
  if (ref_l1 >= 0) row.note += fmt::format(" (unjittered {:.3f})", ref_l1);
  // Elastic runs conserve the total within 1%, runs with failure account for it within 5%
  // (plastic work and viscous heat are in the internal energy); no runaway beyond the health
  // check's 4 x impact velocity.
  row.pass = r.healthy() && r.energy_closure < (failure ? 0.05 : 0.01);
  if (ref_l1 >= 0) row.pass = row.pass && r.l1 <= stress::jitter_l1_bound(ref_l1);
  print_row(row);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Stability stress table (issue 15): rubber rings, oscillating plate, flyer plate at four "
      "velocities and three spacings, jittered lattice. SI units."};
  bool smoke = false, fine = false;
  std::string only = "rings,plate,flyer,jitter", csv;
  app.add_flag("--smoke", smoke, "one small run of each scene");
  app.add_flag("--fine", fine, "also the plate at 1 mm (about 10 minutes on one core)");
  app.add_option("--only", only, "comma-separated scenes: rings, plate, flyer, jitter");
  app.add_option("--csv", csv, "write the rows to this CSV file");
  CLI11_PARSE(app, argc, argv);
  std::set<std::string> want;
  {
    std::stringstream ss(only);
    for (std::string w; std::getline(ss, w, ',');) want.insert(w);
  }
  using namespace stress;
  header();
  using RL = sph::RandlesLibersky;
  using Fixed = sph::FixedConnectivity;
  using HG = sph::RateHourglass;
  const double ring_end = smoke ? 2e-5 : 3e-4;
  if (want.count("rings")) {
    const std::string gray = "rubber rings, corrected, all neighbours";
    rings<RingsScheme<>>(2e-3, "0.5x", gray, ring_end);
    if (!smoke) {
      rings<RingsScheme<>>(1e-3, "1x", gray, ring_end);
      rings<RingsScheme<>>(0.5e-3, "2x (Gray)", gray, ring_end);
      rings<RingsScheme<sph::NoCorrection>>(1e-3, "1x", "rubber rings, uncorrected, all neighbours",
                                            ring_end);
      rings<RingsScheme<RL, Fixed>>(1e-3, "1x", "rubber rings, corrected, fixed connectivity",
                                    ring_end);
      rings<RingsScheme<RL, Fixed, HG>>(
          1e-3, "1x", "rubber rings, corrected, fixed connectivity + hourglass control", ring_end);
    }
  }
  if (want.count("plate")) {
    const std::string fixed = "corrected, fixed connectivity + hourglass control";
    const std::string all = "corrected, all neighbours";
    if (smoke) {
      plate<PlateScheme<RL, Fixed, HG>>(fixed, 4e-3, "0.5x", 0.01, 0.05);
    } else {
      // 1.2 s: the zero crossings from T/2 on span more than 3 measured periods.
      plate<PlateScheme<RL, Fixed, HG>>(fixed, 4e-3, "0.5x", 0.01, 1.2);
      plate<PlateScheme<RL, Fixed, HG>>(fixed, 2e-3, "1x (Gray)", 0.01, 1.2);
      // About 10 minutes on one core: only with --fine.
      if (fine) plate<PlateScheme<RL, Fixed, HG>>(fixed, 1e-3, "2x", 0.01, 1.2);
      plate<PlateScheme<RL, Fixed, HG>>(fixed, 2e-3, "1x (Gray)", 0.05, 1.2);
      plate<PlateScheme<>>(all, 4e-3, "0.5x", 0.01, 1.2);
      plate<PlateScheme<>>(all, 2e-3, "1x (Gray)", 0.01, 1.2);
    }
  }
  const auto sic = shatter::material::make_elastic(3215.0, 449e9, 0.16);
  const auto jh1 = shatter::material::presets::sic_jh1();
  const double base = 0.391e-3;  // 8 particles through the 3.128 mm flyer
  if (want.count("flyer")) {
    std::vector<double> speeds{148, 500, 1000, 2000};
    std::vector<std::pair<double, std::string>> res{
        {2 * base, "0.5x"}, {base, "1x"}, {0.5 * base, "2x (chapter)"}};
    if (smoke) speeds = {2000}, res = {{2 * base, "0.5x"}};
    for (double v : speeds)
      for (const auto& [s, label] : res) {
        flyer<FlyerElastic>("flyer plate, elastic SiC", sic, v, s, label, false);
        flyer<FlyerSpall>("flyer plate, JH-1 SiC + springs, failure on", jh1, v, s, label, true);
      }
  }
  if (want.count("jitter")) {
    std::vector<std::pair<double, std::string>> res{{base, "1x"}, {0.5 * base, "2x (chapter)"}};
    if (smoke) res = {{2 * base, "0.5x"}};
    const std::string el = "flyer plate, elastic SiC, ";
    for (const auto& [s, label] : res) {
      // The library's reference scheme (fixed connectivity, default radius).
      const auto ref = flyer<FlyerElastic>(el + "fixed, lattice", sic, 148, s, label, false);
      flyer<FlyerElastic>(el + "fixed, jittered 10%", sic, 148, s, label, false, {0.1}, ref.l1);
      flyer<FlyerElastic>(el + "fixed, jittered 10% (impact rows too)", sic, 148, s, label, false,
                          {0.1, false}, ref.l1);
      // A wider fixed radius: 2.1 spacings keeps the diagonals whatever the jitter.
      const auto wide = flyer<FlyerElastic>(el + "fixed radius 2.1 s, lattice", sic, 148, s, label,
                                            false, {0.0, true, 2.1});
      flyer<FlyerElastic>(el + "fixed radius 2.1 s, jittered 10%", sic, 148, s, label, false,
                          {0.1, true, 2.1}, wide.l1);
      // Ordinary SPH.
      const auto all =
          flyer<FlyerElasticAll>(el + "all neighbours, lattice", sic, 148, s, label, false);
      flyer<FlyerElasticAll>(el + "all neighbours, jittered 10%", sic, 148, s, label, false, {0.1},
                             all.l1);
    }
  }
  int failed = 0;
  for (const auto& r : rows) failed += !r.pass;
  fmt::print("\n{} rows, {} failing their checks\n", rows.size(), failed);
  if (!csv.empty()) {
    std::vector<std::string> head{"scene",
                                  "resolution",
                                  "velocity_m_per_s",
                                  "steps",
                                  "energy_closure",
                                  "min_pair_same_body_per_spacing",
                                  "min_pair_other_body_per_spacing",
                                  "max_speed_per_impact_velocity",
                                  "health",
                                  "checks",
                                  "pass"};
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) {
      fmt::print(stderr, "--csv: cannot write {}\n", csv);
      return 1;
    }
    for (std::size_t k = 0; k < head.size(); ++k) fmt::print(f, "{}{}", k ? "," : "", head[k]);
    fmt::print(f, "\n");
    for (const auto& r : rows)
      fmt::print(f, "\"{}\",\"{}\",{},{},{},{},{},{},\"{}\",\"{}\",{}\n", r.scene, r.resolution,
                 r.velocity, r.o.steps, r.o.energy_closure, r.o.min_same, r.o.min_other,
                 r.o.max_speed, r.o.healthy() ? "ok" : r.o.stopped, r.note, r.pass ? 1 : 0);
    std::fclose(f);
  }
  return 0;
}
