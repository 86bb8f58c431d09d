// SPDX-License-Identifier: MIT
// Run time against error (issue: speed). The elastic flyer-plate impact with its exact solution,
// swept over spacing, kernel, h/spacing, gradient correction and interaction list, in 1D and 2D;
// and the JH-1 spall test, scored by self-convergence of the pullback and spall-plane position.
// Writes DIR/accuracy_vs_time.csv and DIR/spall_convergence.csv; bench/scripts/
// plot_accuracy.py draws the error against wall time with the Pareto front.
//
// 2D case: the plate impact LAMMPS SMD was run on (../shared/reference/lammps_smd_plate_impact
// .txt): SiC flyer 2 mm on target 4 mm, 20 mm wide, scored over [0, 0.845 us], the window before
// the edge release reaches the centre line. 1D case: the chapter's 3.128 mm on 6.256 mm, scored
// over [0, 6w/C_l].
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <limits>
#include <shatter/bond/rules.hpp>
#include <shatter/io/csv.hpp>
#include <shatter/kernel/cubic_spline.hpp>
#include <shatter/kernel/wendland_c2.hpp>
#include <shatter/kernel/wendland_c4.hpp>
#include <shatter/material/presets.hpp>
#include <string>
#include <vector>
#include "flyer_plate/case.hpp"

namespace sc = cases;
namespace sk = shatter::kernel;
namespace sp = shatter::sph;

namespace {

template <int Dim, class K, class Corr, class Inter>
struct Scheme : shatter::SchemeDefaults<Dim> {
  using Kernel = K;
  using Correction = Corr;
  using Interaction = Inter;
};

struct Row {
  int dim;
  std::string kernel, correction, interaction;
  double h_ratio, spacing, alpha;
  std::size_t particles, steps;
  double wall_s, l1;
};

template <int Dim, class K, class Corr, class Inter>
Row run_one(const sc::FlyerPlateConfig& cfg) {
  const auto sic = shatter::material::make_elastic(3215.0, 449e9, 0.16);
  const auto r = sc::run_flyer_plate<Scheme<Dim, K, Corr, Inter>>(cfg, sic);
  return {Dim,       K::name,     Corr::name, Inter::name,   cfg.h_ratio,    cfg.spacing,
          cfg.alpha, r.particles, r.steps,    r.wall_time_s, r.l1_difference};
}

template <int Dim, class K>
void by_policies(const sc::FlyerPlateConfig& cfg, bool all_policies, std::vector<Row>& rows) {
  auto add = [&](Row r) {
    fmt::print(
        "{}D {:13s} {:17s} {:5s} h/s {:.2f} alpha {:.2f} spacing {:.4g} mm: {:6d} "
        "particles {:5d} steps {:7.3f} s  L1 {:.4f}\n",
        r.dim, r.kernel, r.correction, r.interaction, r.h_ratio, r.alpha, r.spacing * 1e3,
        r.particles, r.steps, r.wall_s, r.l1);
    std::fflush(stdout);
    rows.push_back(r);
  };
  add(run_one<Dim, K, sp::RandlesLibersky, sp::FixedConnectivity>(cfg));
  if (!all_policies) return;
  add(run_one<Dim, K, sp::NoCorrection, sp::FixedConnectivity>(cfg));
  add(run_one<Dim, K, sp::RandlesLibersky, sp::AllNeighbours>(cfg));
  add(run_one<Dim, K, sp::NoCorrection, sp::AllNeighbours>(cfg));
}

template <int Dim>
void by_kernel(const std::string& k, const sc::FlyerPlateConfig& cfg, bool all,
               std::vector<Row>& rows) {
  if (k == sk::CubicSpline::name) by_policies<Dim, sk::CubicSpline>(cfg, all, rows);
  if (k == sk::WendlandC2::name) by_policies<Dim, sk::WendlandC2>(cfg, all, rows);
  if (k == sk::WendlandC4::name) by_policies<Dim, sk::WendlandC4>(cfg, all, rows);
}

template <int Dim>
struct Spall : shatter::SchemeDefaults<Dim> {
  using Materials =
      shatter::material::Set<shatter::material::JH1<shatter::material::Polynomial<double>>>;
  using Bonds = shatter::bond::PseudoSpring<shatter::bond::MeanDamage>;
};

/// JH-1 spall at 8 ... N particles through the flyer with the flyer_plate example's defaults
/// (h/s 1.5, alpha = beta = 1); pullback and spall-plane position against the finest level.
/// Appends dim, spacing, wall time, pullback, |error|, plane position, |error| to cols.
template <int Dim>
void spall_convergence(const std::vector<int>& levels, std::vector<std::vector<double>>& cols) {
  sc::FlyerPlateConfig cfg;
  cfg.h_ratio = 1.5;
  cfg.alpha = cfg.beta = 1.0;
  // 1D to 2 us; 2D (50 mm wide) to 1.6 us, before the edge release reaches the centre line.
  cfg.end_time = Dim == 1 ? 2.0e-6 : 1.6e-6;
  std::vector<sc::FlyerPlateResult<Dim>> runs;
  for (int n : levels) {
    cfg.spacing = cfg.flyer_thickness / n;
    runs.push_back(sc::run_flyer_plate<Spall<Dim>>(cfg, shatter::material::presets::sic_jh1()));
  }
  const auto& fine = runs.back();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const double e_dv = std::abs(r.pullback.pullback() - fine.pullback.pullback());
    const double e_x = std::abs(r.spall_plane_position_m - fine.spall_plane_position_m);
    fmt::print(
        "spall {}D {:3d} particles/flyer ({:7d} particles): {:7.3f} s  pullback {:.2f} m/s "
        "(|d| {:.2f})  spall plane {:.3f} mm (|d| {:.3f})  broken springs {}  steps {}  "
        "contact searches {}\n",
        Dim, levels[k], r.particles, r.wall_time_s, r.pullback.pullback(), e_dv,
        r.spall_plane_position_m * 1e3, e_x * 1e3, r.broken_springs, r.steps, r.contact_searches);
    for (auto [i, v] : {std::pair{0, double(Dim)},
                        {1, cfg.flyer_thickness / levels[k]},
                        {2, r.wall_time_s},
                        {3, r.pullback.pullback()},
                        {4, e_dv},
                        {5, r.spall_plane_position_m},
                        {6, e_x}})
      cols[i].push_back(v);
  }
}

/// The fastest row whose error is at most `target`, or null.
const Row* fastest_within(const std::vector<Row>& rows, int dim, double target) {
  const Row* best = nullptr;
  for (const auto& r : rows)
    if (r.dim == dim && r.l1 <= target && (!best || r.wall_s < best->wall_s)) best = &r;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run time against error for the flyer-plate impact (shatter bench)."};
  std::string out = "out/bench";
  bool smoke = false, quick = false, spall_only = false;
  int threads = 1;
  std::vector<int> dims{1, 2};
  app.add_option("--out", out, "Output directory")->capture_default_str();
  app.add_option("--dim", dims, "Dimensions to sweep")->check(CLI::IsMember({1, 2}));
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_flag("--quick", quick, "Two spacings and the default kernel only (2D)");
  app.add_flag("--smoke", smoke, "One tiny run of each dimension (CI smoke test)");
  app.add_flag("--spall-only", spall_only,
               "Only the JH-1 spall self-convergence (spall_convergence.csv)");
  CLI11_PARSE(app, argc, argv);
  if (spall_only) dims.clear();
  shatter::set_thread_count(threads);
  std::filesystem::create_directories(out);

  const std::vector<std::string> kernels{"cubic-spline", "wendland-c2", "wendland-c4"};
  std::vector<Row> rows;
  for (int dim : dims) {
    sc::FlyerPlateConfig cfg;
    std::vector<double> spacings;
    if (dim == 1) {
      cfg.end_time = 1.6e-6;  // past 6w/C_l
      for (int n : {8, 16, 32, 64}) spacings.push_back(cfg.flyer_thickness / n);
    } else {
      cfg.flyer_thickness = 2e-3;
      cfg.target_thickness = 4e-3;
      cfg.width = 20e-3;
      cfg.end_time = 0.9e-6;
      cfg.l1_window = 0.845e-6;
      spacings = {2e-4, 1.414e-4, 1e-4, 0.707e-4};
    }
    if (smoke) spacings = {dim == 1 ? cfg.flyer_thickness / 4 : 5e-4};
    if (quick && dim == 2) spacings = {2e-4, 1e-4};
    for (double s : spacings) {
      cfg.spacing = s;
      for (const auto& k : kernels) {
        if ((smoke || (quick && dim == 2)) && k != "wendland-c2") continue;
        for (double hr : {1.0, 1.2, 1.5}) {
          if (smoke && hr != 1.2) continue;
          for (double alpha : {0.5, 1.0}) {
            if (smoke && alpha != 1.0) continue;
            cfg.h_ratio = hr;
            cfg.alpha = alpha;
            cfg.beta = alpha;
            // The finest 2D level only for the default policies (the others cost minutes).
            const bool all = !(dim == 2 && s < 0.9e-4);
            if (dim == 1)
              by_kernel<1>(k, cfg, all, rows);
            else
              by_kernel<2>(k, cfg, all, rows);
          }
        }
      }
    }
  }
  std::vector<std::vector<double>> cols(9);
  std::vector<std::string> labels;
  for (const auto& r : rows) {
    for (auto [i, v] : {std::pair{0, double(r.dim)},
                        {1, r.h_ratio},
                        {2, r.alpha},
                        {3, r.spacing},
                        {4, double(r.particles)},
                        {5, double(r.steps)},
                        {6, r.wall_s},
                        {7, r.particles * double(r.steps) / r.wall_s},
                        {8, r.l1}})
      cols[i].push_back(v);
    labels.push_back(fmt::format("{}|{}|{}", r.kernel, r.correction, r.interaction));
  }
  // The text column (kernel|correction|interaction) goes to a side file; CSV stays numeric.
  if (!spall_only)
    shatter::io::write_csv(out + "/accuracy_vs_time.csv",
                           {"dim", "h_ratio", "alpha_beta", "spacing_m", "particles", "steps",
                            "wall_s", "particle_steps_per_s", "l1_error"},
                           cols);
  if (FILE* f =
          spall_only ? nullptr : std::fopen((out + "/accuracy_vs_time_labels.txt").c_str(), "w")) {
    fmt::print(f, "kernel|correction|interaction, one line per row of accuracy_vs_time.csv\n");
    for (const auto& l : labels) fmt::print(f, "{}\n", l);
    std::fclose(f);
  }
  for (int dim : dims)
    for (double target : {0.02, 0.05}) {
      const Row* b = fastest_within(rows, dim, target);
      if (b)
        fmt::print(
            "{}D fastest with L1 <= {:.0f}%: {} {} {} h/s {:.2f} alpha=beta {:.2f} "
            "spacing {:.4g} mm: {:.3f} s, L1 {:.4f}\n",
            dim, 100 * target, b->kernel, b->correction, b->interaction, b->h_ratio, b->alpha,
            b->spacing * 1e3, b->wall_s, b->l1);
      else
        fmt::print("{}D: no run reached L1 <= {:.0f}%\n", dim, 100 * target);
    }

  // JH-1 spall: pullback and spall-plane position against the finest run (self-convergence).
  std::vector<std::vector<double>> sc_cols(7);
  if (smoke) {
    spall_convergence<1>({8, 16}, sc_cols);
  } else {
    spall_convergence<1>({8, 16, 32, 64, 128}, sc_cols);
    spall_convergence<2>({8, 11, 16, 23, 32, 45, 64}, sc_cols);
  }
  shatter::io::write_csv(out + "/spall_convergence.csv",
                         {"dim", "spacing_m", "wall_s", "pullback_m_per_s",
                          "pullback_error_m_per_s", "spall_plane_position_m", "position_error_m"},
                         sc_cols);
  if (!spall_only) fmt::print("wrote {}/accuracy_vs_time.csv\n", out);
  fmt::print("wrote {}/spall_convergence.csv\n", out);
  return 0;
}
