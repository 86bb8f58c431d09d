// SPDX-License-Identifier: MIT
// Strong and weak scaling of the MPI communication policy (solver/mpi.hpp) on the flyer-plate
// scene of examples/flyer_plate (JH-1 SiC, pseudo-springs, penalty contact): run it under
// `mpirun -np N mpi_scaling ...` for N = 1, 2, ... and compare the lines. Prints one line per
// run: particles, the spread of owned particles and the ghosts per rank, steps, the stepping
// wall time (setup excluded), throughput, the halo bytes all ranks send per step, and the time
// the slowest rank spent in halo exchanges and in global reductions (a reduction waits for the
// slowest rank, so its time holds the load imbalance too). Built with -DSHATTER_MPI=ON.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <shatter/bond/rules.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/solver/mpi.hpp>

#include "common/options.hpp"
#include "flyer_plate/case.hpp"

using namespace shatter;

namespace {
template <int Dim>
struct Spall : SchemeDefaults<Dim> {
  using Materials = material::Set<material::JH1<material::Polynomial<double>>>;
  using Bonds = bond::PseudoSpring<bond::MeanDamage>;
  using Communication = solver::Mpi;
};

template <int Dim>
int run(cases::FlyerPlateConfig cfg, bool weak) {
  const int ranks = solver::Mpi{}.ranks(), rank = solver::Mpi{}.rank();
  if (weak) cfg.width *= ranks;  // the same particles per rank (2D: the width; 3D: width and depth)
  if (weak && Dim == 3) cfg.depth = cfg.width / ranks;
  const auto jh1 = material::presets::sic_jh1();
  Simulation<Spall<Dim>> sim;
  const auto mats = cases::add_flyer_plate_bodies(sim, cfg, jh1, jh1);
  sim.communication.halo_margin = 2.2 * cfg.velocity * cfg.end_time;
  cases::configure(sim, cfg);
  const auto t0 = std::chrono::steady_clock::now();
  sim.initialise();
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto r = cases::run_flyer_plate_in(cfg, sim, mats);
  auto& c = sim.communication;
  const double owned = double(sim.owned());
  const double lo = c.min(owned), hi = -c.min(-owned);
  const double ghosts = -c.min(-double(c.ghosts()));
  const double ex = -c.min(-c.exchange_seconds()), red = -c.min(-c.reduce_seconds());
  const double bytes = c.sum(double(c.bytes_sent())) / double(std::max<std::size_t>(1, r.steps));
  const double per_step = double(c.reductions()) / double(std::max<std::size_t>(1, r.steps));
  if (rank == 0) {
    std::printf(
        "%s %dD ranks %d: particles %zu, owned %.0f-%.0f, ghosts <= %.0f, steps %zu, setup %.2f "
        "s, stepping %.2f s, %.3g particle-steps/s, halo %.4g bytes/step, exchange %.3f s, "
        "reductions %.3f s (%.1f a step), status %s\n",
        weak ? "weak" : "strong", Dim, ranks, r.particles, lo, hi, ghosts, r.steps, setup,
        r.wall_time_s, double(r.particles) * double(r.steps) / r.wall_time_s, bytes, ex, red,
        per_step, r.status.c_str());
    std::fflush(stdout);
  }
  return r.status == "completed" ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  solver::MpiEnvironment mpi(argc, argv);
  cases::FlyerPlateConfig cfg;
  cfg.end_time = 1.0e-6;
  int dim = 2;
  bool weak = false, smoke = false;
  CLI::App app{"MPI scaling of the flyer-plate scene (run under mpirun -np N)"};
  app.add_option("--dim", dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  app.add_option("--spacing", cfg.spacing, "Particle spacing [m]")->capture_default_str();
  app.add_option("--width", cfg.width, "Plate width (y, and z in 3D) [m]")->capture_default_str();
  app.add_option("--end-time", cfg.end_time, "End time [s]")->capture_default_str();
  app.add_flag("--weak", weak, "Weak scaling: the width grows with the ranks");
  app.add_flag("--smoke", smoke, "A tiny run (the CTest smoke test)");
  CLI11_PARSE(app, argc, argv);
  if (smoke) cfg.spacing = 0.5e-3, cfg.width = 6e-3, cfg.end_time = 0.2e-6;
  return cases::guarded("mpi_scaling",
                        [&] { return dim == 3 ? run<3>(cfg, weak) : run<2>(cfg, weak); });
}
