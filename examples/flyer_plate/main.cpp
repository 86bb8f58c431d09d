// SPDX-License-Identifier: MIT
// Flyer-plate spall test (chapter section 7.4, figs. 7.11-7.12): SiC flyer on a SiC target at
// 148 m/s, 2D plane strain by default (1D uniaxial strain and 3D too), JH-1 with pseudo-springs.
// Writes the target's free-surface velocity, energies, a summary with the spall figures, the final
// damage field and VTK snapshots; plot.py draws them over the exact elastic pulse. Built with
// -DSHATTER_MPI=ON it runs under `mpirun -np N` too (solver/mpi.hpp): the same options, the
// outputs written once by rank 0, the VTK snapshots one piece per rank.
#include "flyer_plate/program.hpp"

using namespace flyer_program;

// The plane-strain schemes, the default --dim, here: one unit fewer to parse the library for
// (the others: run_1d.cpp, run_axisymmetric.cpp, run_3d.cpp).
int flyer_program::run_2d(const Options& o) {
  return by_kernel<2>(o);
}

int main(int argc, char** argv) {
  const sc::Processes procs(argc, argv);
  Options o;
  CLI::App app{
      "Flyer-plate impact on SiC (pseudo-spring SPH, shatter), chapter section 7.4. SI units "
      "throughout."};
  Options::table().add_options(
      app, o, {{"crack-strength", [&] { sc::add_spring_reads_option(app, o.spring_input); }}});
  app.add_option("--gauge-depth", o.gauge_depths,
                 "Gauges on the target's centre line at these depths below its free surface [m] "
                 "(repeatable): gauge_<k>.csv with the state there and the free-surface velocity "
                 "its right-going characteristic predicts")
      ->check(sc::non_negative("m"));
  sc::option(app, "--snapshot-interval", o.snapshot_interval, "VTK snapshot interval [s]")
      ->check(sc::positive("s"));
  sc::add_vtk_format_option(app, o.vtk_format);
  sc::option(app, "--out", o.out, "Output directory")->check(sc::given());
  sc::option(app, "--threads", o.threads, "OpenMP threads (0: all)")->check(sc::threads_option());
  sc::add_checkpoint_options(app, o.checkpoint);
  sc::add_profile_option(app, o.profile_phases);
  sc::add_scene_options(app, "flyer_plate");
#ifdef SHATTER_WITH_MPI
  sc::add_halo_margin_option(app, o.halo_margin, "2.2 velocity x end time, no migration");
#endif
  o.rank = procs.rank;
  o.ranks = procs.ranks;
  CLI11_PARSE(app, argc, argv);
  sc::install_stop_handlers();
  sc::warn_threads("flyer_plate", o.threads);
  // The elastic pulse is most accurate at alpha = beta = 0.5; a brittle model needs 1: with 0.5
  // the ringing behind the fronts fails the ceramic before the release waves meet (pullback
  // 22 m/s instead of 36, bench/README.md).
  const bool elastic = o.flyer() == "elastic" && o.target() == "elastic";
  const double visc = elastic ? 0.5 : 1.0;  // the same with damage off
  if (!app.count("--alpha")) o.alpha = visc;
  if (!app.count("--beta")) o.beta = visc;
  o.kappa_shear = o.kappa;
  o.limiter = shatter::sph::limiter_from(o.slope_limiter);
  o.spring_reads = sc::spring_input(o.spring_input);
#ifdef SHATTER_FLYER_ONE_KERNEL
  if (o.kernel != "wendland-c2") {
    fmt::print(stderr,
               "flyer_plate: this build has the Wendland C2 kernel only "
               "(-DSHATTER_FLYER_ALL_KERNELS=OFF, the sanitizer build of scripts/sanitize.sh), "
               "not --kernel {}\n",
               o.kernel);
    return 2;
  }
#endif
#ifdef SHATTER_FLYER_NO_3D
  if (o.dim == "3" || o.dim == "axisymmetric") {
    fmt::print(stderr,
               "flyer_plate: this build has --dim 1 and 2 only (-DSHATTER_FLYER_3D=OFF, the "
               "sanitizer build of scripts/sanitize.sh), not --dim {}\n",
               o.dim);
    return 2;
  }
#endif
#ifdef SHATTER_FLYER_2D_ONLY
  if (o.dim != "2") {
    fmt::print(stderr,
               "flyer_plate: this build has --dim 2 only (-DSHATTER_FLYER_ALL_DIMS=OFF, the MPI "
               "build of scripts/mpi-test.sh), not --dim {}\n",
               o.dim);
    return 2;
  }
#endif
  if (o.dissipation == "riemann" && app.count("--kernel") && o.kernel != "wendland-c2") {
    fmt::print(stderr,
               "flyer_plate: --dissipation riemann is built with the Wendland C2 kernel only "
               "(its results do not depend on the kernel), not --kernel {}\n",
               o.kernel);
    return 2;
  }
  if (o.dissipation == "riemann") o.kernel = "wendland-c2";
  const int status = cases::guarded("flyer_plate", [&] {
    o.validate();
    if (o.ranks > 1) {  // what the MPI policy does not do yet (solver/mpi.hpp)
      shatter::require(o.gauge_depths.empty(), "flyer_plate", "--gauge-depth under MPI",
                       double(o.gauge_depths.size()),
                       "none yet (gauges read one rank's particles)");
    }
    o.plan = sc::checkpoint_plan(o.checkpoint, o.out, app, o.end_time, "flyer_plate", {}, o.rank,
                                 o.ranks);
    std::filesystem::create_directories(o.out);
    shatter::set_thread_count(o.threads);
    if (o.rank == 0) sc::write_run_json(o.out, app, argc, argv);
    return by_dim(o);
  });
  return procs.end(status);  // under mpirun, one rank's error ends every rank
}
