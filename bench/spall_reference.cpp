// SPDX-License-Identifier: MIT
// The convergence table of the 1D Lagrangian reference (analysis/lagrangian_1d.hpp) on the
// chapter's spall case: SiC JH-1 of table 7.1 (C = 0 unless --rate), 3.128 mm on 6.256 mm at
// 148 m/s. Per resolution: plateau, arrival, pullback and its time, spall plane, the widths of
// the D = 1 and D >= 0.5 bands, the peak tension. bench/README.md "What sets the spall band"
// holds a table of it beside the SPH's. --history DIR writes each run's free-surface history
// and its final zone profile (depth, damage, plastic strain, peak tension).
// The gauge at --gauge-depth (2 mm, outside the band) gives the pullback its right-going
// characteristic J+ = u - sigma_xx / (rho0 C_l) carries to the free surface (Meyers 1994,
// Dynamic Behavior of Materials, sections 2.2 and 3.1), as the SPH example's gauges do, so the
// attenuation between the band and the free surface can be told from the band's own signal.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <shatter/analysis/lagrangian_1d.hpp>
#include <shatter/analysis/plate_impact.hpp>
#include <shatter/analysis/signal.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/material/wave_speed.hpp>
#include <string>
#include <vector>

using namespace shatter;

int main(int argc, char** argv) {
  CLI::App app{"Convergence of the 1D Lagrangian reference on the JH-1 spall case"};
  std::vector<int> zones{100, 200, 400, 800, 1600, 3200};
  double c_quad = 1.5, c_linear = 0.06, cfl = 0.5, end_time = 1.6e-6, gauge_depth = 2e-3;
  bool rate = false, smoke = false;
  std::string history;
  app.add_option("--zones", zones, "zones through the target, one run each")
      ->check(CLI::Range(4, 1000000));
  app.add_option("--c-quad", c_quad, "von Neumann-Richtmyer quadratic coefficient");
  app.add_option("--c-linear", c_linear, "Landshoff linear coefficient");
  app.add_option("--cfl", cfl, "Courant number");
  app.add_option("--end-time", end_time, "end time [s]");
  app.add_option("--gauge-depth", gauge_depth, "gauge depth below the free surface [m]")
      ->check(CLI::Range(0.0, 6.256e-3));
  app.add_flag("--rate", rate, "keep the preset's rate constant C = 0.009 (table 7.1 has none)");
  app.add_option("--history", history,
                 "folder for each run's free-surface history and final zone profile (csv)");
  app.add_flag("--smoke", smoke, "one coarse run (CI)");
  CLI11_PARSE(app, argc, argv);
  if (smoke) zones = {50};
  try {
    const auto base = material::presets::sic_jh1();
    auto q = base.params();
    if (!rate) q.C = 0;
    const material::JH1<material::Polynomial<double>> jh1(base.eos(), q);
    const double cl = material::longitudinal_speed(jh1), rho0 = jh1.reference_density();
    std::printf("# SiC JH-1 (table 7.1, C = %g), 148 m/s, c_quad %g, c_linear %g, cfl %g\n", q.C,
                c_quad, c_linear, cfl);
    std::printf(
        "# zones  dx_mm  plateau  arrival_us  pullback  t_min_us  plane_mm  D1_zones  "
        "D1_mm  D1_extent_mm  D05_mm  peak_GPa  dv_acoustic  gauge_pullback  gauge_peak_GPa  "
        "wall_s\n");
    for (int n : zones) {
      analysis::Lagrangian1dConfig cfg;
      cfg.target_zones = n, cfg.c_quad = c_quad, cfg.c_linear = c_linear, cfg.cfl = cfl;
      cfg.end_time = end_time;
      cfg.gauge_depths = {gauge_depth};
      const auto start = std::chrono::steady_clock::now();
      const auto r = analysis::run_lagrangian_1d(jh1, cfg);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const analysis::ElasticPlateImpact ex{cfg.velocity, r.flyer_thickness, r.target_thickness,
                                            cl};
      const auto pb = analysis::find_pullback(r.time, r.velocity, ex.arrival(), ex.pulse_length(),
                                              0.05 * cfg.velocity);
      const auto d1 = analysis::damage_band(r, 1.0), d05 = analysis::damage_band(r, 0.5);
      const double peak = analysis::peak_tension(r);
      const auto& g = r.gauges.front();
      std::vector<double> t_fs, j_plus;
      double gauge_peak = 0;
      for (std::size_t k = 0; k < r.gauge_time.size(); ++k) {
        t_fs.push_back(r.gauge_time[k] + g.depth / cl);
        j_plus.push_back(g.velocity[k] - g.sigma_xx[k] / (rho0 * cl));
        gauge_peak = std::max(gauge_peak, g.sigma_xx[k]);
      }
      const auto gpb = analysis::find_pullback(t_fs, j_plus, ex.arrival(), ex.pulse_length(),
                                               0.05 * cfg.velocity);
      std::printf(
          "%7d  %.4f  %7.2f  %.4f  %7.2f  %.4f  %.4f  %4zu  %.4f  %.4f  %.4f  %.4f  %.2f  "
          "%.2f  %.4f  %.1f\n",
          n, 1e3 * r.zone_thickness, pb.plateau,
          1e6 * analysis::first_crossing(r.time, r.velocity, 0.5 * cfg.velocity), pb.pullback(),
          1e6 * pb.time_of_minimum, 1e3 * d1.centre, d1.zones, 1e3 * d1.width, 1e3 * d1.extent,
          1e3 * d05.width, 1e-9 * peak, 2 * peak / (rho0 * cl), gpb.pullback(), 1e-9 * gauge_peak,
          wall);
      std::fflush(stdout);
      if (!history.empty()) {
        const std::string path = fmt::format("{}/reference_{}.csv", history, n);
        std::FILE* f = std::fopen(path.c_str(), "w");
        if (!f) throw Error("cannot write " + path);
        std::fprintf(f, "time_s,velocity_m_per_s\n");
        for (std::size_t k = 0; k < r.time.size(); ++k)
          std::fprintf(f, "%.9e,%.6f\n", r.time[k], r.velocity[k]);
        std::fclose(f);
        // The final zone profile, for row-by-row comparisons with the SPH's final_state.csv.
        const std::string zpath = fmt::format("{}/reference_{}_zones.csv", history, n);
        std::FILE* z = std::fopen(zpath.c_str(), "w");
        if (!z) throw Error("cannot write " + zpath);
        std::fprintf(z, "depth_m,damage,plastic_strain,peak_tension_pa\n");
        for (std::size_t j = 0; j < r.depth.size(); ++j)
          std::fprintf(z, "%.9e,%.6f,%.6e,%.6e\n", r.depth[j], r.damage[j], r.plastic_strain[j],
                       r.peak_tension[j]);
        std::fclose(z);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "spall_reference: %s\n", e.what());
    return 1;
  }
  return 0;
}
