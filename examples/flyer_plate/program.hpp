// SPDX-License-Identifier: MIT
#pragma once
// The flyer_plate program (main.cpp) apart from main(): its options, schemes, outputs and the
// dispatch over --dim, --kernel, --dissipation and the materials.
// Flyer-plate spall test (chapter section 7.4, figs. 7.11-7.12): SiC flyer on a SiC target at
// 148 m/s, 2D plane strain by default (1D uniaxial strain and 3D too), JH-1 with pseudo-springs.
// Writes the target's free-surface velocity, energies, a summary with the spall figures, the final
// damage field and VTK snapshots; plot.py draws them over the exact elastic pulse. Built with
// -DSHATTER_MPI=ON it runs under `mpirun -np N` too (solver/mpi.hpp): the same options, the
// outputs written once by rank 0, the VTK snapshots one piece per rank.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include <shatter/bond/rules.hpp>
#include <shatter/boundary/symmetry_plane.hpp>
#include <shatter/formulation/axisymmetric.hpp>
#include <shatter/io/csv.hpp>
#include <shatter/io/json.hpp>
#include <shatter/kernel/cubic_spline.hpp>
#include <shatter/kernel/wendland_c2.hpp>
#include <shatter/kernel/wendland_c4.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/observe/crack_output.hpp>
#include <shatter/observe/output.hpp>
#include <shatter/version.hpp>

#include "common/checkpoint.hpp"
#include "common/config_table.hpp"
#include "common/options.hpp"
#include "common/processes.hpp"
#include "common/run_record.hpp"
#include "common/scene_file.hpp"
#include "flyer_plate/case.hpp"

namespace flyer_program {

namespace sc = cases;
namespace ob = shatter::observe;
namespace m = shatter::material;

/// \brief The program's configuration: the case's (FlyerPlateConfig) and what the program
/// chooses besides (materials by name, damage, the dimension, kernel and dissipation), each
/// field written once in table(), and the run's choices (outputs, threads, checkpoints).
struct Options : sc::FlyerPlateConfig {
  Options() {
    // Defaults from bench/accuracy_vs_time (bench/README.md): on the 2D error-against-time
    // Pareto front every point has h/s = 1.5 and, for the elastic pulse, alpha = beta = 0.5;
    // Wendland C2 is within 0.2% of the cubic spline there and free of the pairing instability.
    h_ratio = 1.5;
  }
  std::string material = "sic-jh1", flyer_material, target_material;  // empty: --material
  bool damage = true;  ///< false: the failure algorithm off in both materials
  std::string dim = "2", kernel = "wendland-c2", dissipation = "monaghan";
  std::string slope_limiter = "minmod";  ///< --limiter (FlyerPlateConfig::limiter)
  std::string spring_input = "damage";   ///< --spring-reads (FlyerPlateConfig::spring_reads)
  std::string out = "out/flyer_plate", vtk_format = "binary";
  int threads = 0;
  double rho = 3215.0, E = 449e9, nu = 0.16;  // SiC (chapter section 7.4)
  double snapshot_interval = 0.25e-6;
  std::vector<double> gauge_depths;  ///< [m] below the target's free surface (CentreLineGauges)
  double halo_margin = 0;            ///< MPI halo beyond the step's reach [m]; 0: 2.2 v t_end
  int rank = 0, ranks = 1;           ///< MPI (one process: 0 of 1)
  sc::CheckpointOptions checkpoint;
  shatter::observe::CheckpointPlan plan;  // from `checkpoint` and the scene (main)
  const std::string& flyer() const { return flyer_material.empty() ? material : flyer_material; }
  const std::string& target() const { return target_material.empty() ? material : target_material; }
  int dimensions() const { return dim == "axisymmetric" ? 2 : std::stoi(dim); }

  /// The options of the configuration, each once: the program's own fields and the case's
  /// (FlyerPlateConfig::table()) in the order of --help and the scene files.
  static const sc::ConfigTable<Options>& table();
  /// \brief Checks the configuration as the command line does (table()) and as the case does
  /// (FlyerPlateConfig::validate for the dimension of --dim).
  void validate() const {
    table().validate(*this, "flyer_plate");
    FlyerPlateConfig::validate(dimensions());
  }
};

inline const sc::ConfigTable<Options>& Options::table() {
  using C = Options;
  using F = sc::Field<C>;
  const auto& base = FlyerPlateConfig::table();
  const auto from = [&](const char* name) { return sc::inherited<C>(base, name); };
  const auto choice = [&](const char* name, std::string C::*member, const char* help,
                          std::vector<std::string> choices) {
    return F{.name = name, .member = member, .help = help, .choices = std::move(choices)};
  };
  const auto material = [&](const char* name, std::string C::*member, std::string help,
                            bool no_default) {
    return F{.name = name,
             .member = member,
             .help = std::move(help),
             .choices = {"elastic"},
             .material = true,
             .no_default = no_default};
  };
  static const sc::ConfigTable<C> t({
      material("material", &C::material,
               "Material of flyer and target: elastic (SiC, E 449 GPa, nu 0.16), a preset (sic-jh1 "
               "is the chapter's table 7.1), a material file (materials/README.md) or inline JSON",
               false),
      material("flyer-material", &C::flyer_material, "Flyer material [default: --material]", true),
      material("target-material", &C::target_material, "Target material [default: --material]",
               true),
      F{.name = "damage",
        .member = &C::damage,
        .help = "on: damage, tensile failure and spring breaking; off: the whole failure "
                "algorithm switched off",
        .choices = {"on", "off"}},
      from("crack-strength"),
      from("crack-energy"),
      from("crack-shear-strength"),
      from("crack-friction"),
      choice("dim", &C::dim,
             "1 (uniaxial strain), 2 (plane strain), 3, or axisymmetric (a disc flyer on a disc "
             "target, the experiment's geometry: the axis along x, radius width/2; energies in J)",
             {"1", "2", "3", "axisymmetric"}),
      from("velocity"),
      from("flyer-thickness"),
      from("target-thickness"),
      from("width"),
      from("depth"),
      from("spacing"),
      from("h-ratio"),
      choice("kernel", &C::kernel, "Smoothing kernel",
             {"cubic-spline", "wendland-c2", "wendland-c4"}),
      from("end-time"),
      from("alpha"),
      from("beta"),
      choice("dissipation", &C::dissipation,
             "Shock dissipation: monaghan (alpha, beta) or riemann (acoustic Riemann flux with "
             "limited reconstruction: kappa, limiter; Wendland C2 only)",
             {"monaghan", "riemann"}),
      from("kappa"),
      choice("limiter", &C::slope_limiter, "Riemann dissipation: slope limiter",
             {"none", "minmod", "van-leer", "mc", "superbee"}),
      from("contact-kappa"),
      from("cfl"),
  });
  return t;
}

// Every material type a preset can have, so one scheme per (dimension, kernel) serves them all;
// each body's update runs on its concrete type, unused types cost an empty loop.
// F: Cartesian (1D, plane strain, 3D) or r-z with the axis along x (--dim axisymmetric: disc
// on disc, the axis y = 0 a symmetry plane).
// V: the Monaghan viscosity or the Riemann dissipation (--dissipation riemann).
template <int Dim, class K, class F = shatter::formulation::Cartesian,
          class V = shatter::sph::MonaghanViscosity>
struct Scheme : shatter::SchemeDefaults<Dim> {
  using Kernel = K;
  using Formulation = F;
  using Viscosity = V;
  using Contact = shatter::contact::BasicPenaltyContact<F>;
  using Boundaries = std::conditional_t<std::is_same_v<F, shatter::formulation::Cartesian>,
                                        shatter::boundary::None,
                                        shatter::boundary::SymmetryPlanes<Dim, double, F>>;
  using Bonds = shatter::bond::PseudoSpring<shatter::bond::MeanDamage>;
  using Communication = cases::Comm;
  using Materials = cases::SolidModels::as<m::Set>;
};

/// Prints one line when the driver starts stepping (after the lattice, the springs and the first
/// evaluation are built), so a run shows progress at once; ob::Progress follows every second.
struct StartLine {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  template <class Sim>
  void on_start(const Sim& sim) const {
    const std::size_t n =
        sim.communication.ranks() > 1 ? sim.communication.sum(sim.owned()) : sim.particles().size();
    if (sim.communication.rank() != 0) return;
    fmt::print(stderr, "[  0.0%] set up {} particles in {:.2f} s; stepping, dt = {:.3e} s\n", n,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
               double(sim.dt()));
  }
  template <class Sim>
  void on_step(const Sim&) const {}
};

/// Writes gauge_<k>.csv for each centre-line gauge (its state and its prediction of the free
/// surface) and returns their summary entries.
template <int Dim>
std::vector<shatter::io::JsonObject> write_gauges(const Options& o,
                                                  const sc::FlyerPlateResult<Dim>& r,
                                                  const sc::CentreLineGauges<Dim>& gauges) {
  namespace io = shatter::io;
  std::vector<io::JsonObject> list;
  for (std::size_t k = 0; k < gauges.gauges().size(); ++k) {
    const auto& g = gauges.gauges()[k];
    auto c = g.columns();
    auto [tp, jp] = gauges.free_surface_prediction(k, r.target_density, r.exact.cl);
    c.add("free_surface_time_s", tp);
    c.add("predicted_free_surface_velocity_m_per_s", jp);
    const std::string file = fmt::format("gauge_{}.csv", k + 1);
    io::write_csv(o.out + "/" + file, c.header, c.data);
    // Largest tension sigma_xx (tension positive) and when; the pullback J+ carries.
    double peak = -std::numeric_limits<double>::infinity(), t_peak = 0, dmg = 0;
    for (std::size_t n = 0; n < g.samples(); ++n) {
      if (!g.valid()[n]) continue;
      if (g.stress(0, 0)[n] > peak) peak = g.stress(0, 0)[n], t_peak = g.time()[n];
      dmg = std::max(dmg, g.damage()[n]);
    }
    const auto pb =
        sc::find_pullback(tp, jp, r.exact.arrival(), r.exact.pulse_length(), 0.05 * o.velocity);
    io::JsonObject e;
    e.set("file", file)
        .set("depth_m", gauges.depths()[k])
        .set("x_m", g.point()[0])
        .set("peak_tension_pa", peak)
        .set("time_of_peak_tension_s", t_peak)
        .set("max_damage", dmg)
        .set("predicted_plateau_m_per_s", pb.plateau)
        .set("predicted_first_minimum_m_per_s", pb.minimum);
    if (pb.recovered)
      e.set("predicted_pullback_m_per_s", pb.pullback());
    else
      e.set_null("predicted_pullback_m_per_s");
    list.push_back(std::move(e));
    fmt::print(
        "gauge {} at {:.3f} mm below the free surface: peak tension {:.3f} GPa at {:.4e} s, "
        "max damage {:.2f}; predicts plateau {:.1f} m/s, first minimum {:.1f} m/s{}\n",
        k + 1, gauges.depths()[k] * 1e3, peak * 1e-9, t_peak, dmg, pb.plateau, pb.minimum,
        pb.recovered ? fmt::format(", pullback {:.1f} m/s", pb.pullback()) : std::string());
  }
  return list;
}

/// Writes the histories, the final state and summary.json (with the gauges' entries); prints the
/// result lines.
template <int Dim, bool Axi = false>
int write_outputs(const Options& o, const sc::FlyerPlateResult<Dim>& r,
                  const sc::FlyerPlateEstimate& est, shatter::io::JsonObject scheme,
                  const shatter::io::JsonObject& recovery,
                  const std::vector<shatter::io::JsonObject>& gauges,
                  const ob::CrackSnapshots& cracks) {
  namespace io = shatter::io;
  io::write_csv(o.out + "/free_surface_velocity.csv", {"time_s", "velocity_m_per_s"},
                {r.time, r.velocity});
  // The exact elastic solution, sampled finely and at both sides of every jump, for the plot.
  std::vector<double> te, ve;
  const double t_end = o.end_time;
  for (int k = 0; k <= 2000; ++k) te.push_back(t_end * k / 2000.0);
  for (double s : r.exact.jumps(0.0, t_end)) {
    te.push_back(s * (1 - 1e-9));
    te.push_back(s);
  }
  std::sort(te.begin(), te.end());
  for (double s : te) ve.push_back(r.exact.velocity(s));
  io::write_csv(o.out + "/exact_elastic.csv", {"time_s", "velocity_m_per_s"}, {te, ve});
  {
    std::vector<std::vector<double>> fs(Dim + 3);
    for (std::size_t i = 0; i < r.final_x.size(); ++i) {
      for (int d = 0; d < Dim; ++d) fs[d].push_back(r.final_x[i][d]);
      fs[Dim].push_back(r.final_damage[i]);
      fs[Dim + 1].push_back(r.final_intact[i]);
      fs[Dim + 2].push_back(r.final_body[i]);
    }
    std::vector<std::string> h{"x_m", "y_m", "z_m"};
    h.resize(Dim);
    for (const char* n : {"damage", "intact_spring_fraction", "body"}) h.push_back(n);
    io::write_csv(o.out + "/final_state.csv", h, fs);
    // The broken and open springs at the end, for the damage map's crack lines.
    cracks.write_csv(o.out + "/cracks_final.csv");
  }
  // Axisymmetric energies are per radian: times 2 pi for the whole discs [J].
  const std::string u = Axi ? "J" : Dim == 1 ? "J_per_m2" : Dim == 2 ? "J_per_m" : "J";
  const double f = Axi ? 2 * std::numbers::pi : 1.0;
  std::vector<std::vector<double>> cols(6);
  for (const auto& e : r.energies)
    for (auto [k, v] : {std::pair{0, e.time},
                        {1, f * e.kinetic},
                        {2, f * e.internal},
                        {3, f * e.contact},
                        {4, f * e.plastic_work},
                        {5, f * e.total()}})
      cols[k].push_back(v);
  io::write_csv(o.out + "/energies.csv",
                {"time_s", "kinetic_" + u, "internal_" + u, "contact_" + u, "plastic_work_" + u,
                 "total_" + u},
                cols);

  // The options as given (the table: alpha, beta and the materials as the run resolved them),
  // then what the run made of them.
  Options given = o;
  given.flyer_material = o.flyer();
  given.target_material = o.target();
  io::JsonObject params = Options::table().json(given);
  params.set("spring_reads", o.spring_input)
      .set("crack_shear_strength_in_use_Pa", o.crack_law().shear_strength)
      .set("formulation", Axi ? "axisymmetric (discs, axis along x)" : "cartesian")
      .set("dimensions", Dim)
      .set("threads", shatter::thread_count())
      .set("mpi_ranks", r.mpi_ranks)
      .set("cores", sc::machine_cores());
  params.set("density_kg_per_m3", r.target_density);
  if (o.flyer() == "elastic" || o.target() == "elastic")
    params.set("youngs_modulus_pa", o.E).set("poisson_ratio", o.nu);
  // A spall signal is the free surface's recovery after the pullback (find_pullback): the
  // recompression reflected from the new free surface at the spall plane makes it speed up
  // again, by more than 5% of the impact velocity, within 3/4 of a pulse length after the
  // plateau; an intact target instead unloads to rest and stays there until the pulse, ringing
  // in the target, comes back. Without that rise there is no pullback and no spall stress.
  const bool spall = r.pullback.recovered;
  io::JsonObject s;
  s.set("shatter_version", std::string(shatter::version_string))
      .set("scheme", std::move(scheme))
      .set("particles", r.particles)
      .set("estimated_bytes", est.bytes)
      .set("state_bytes", r.bytes)
      .set("steps", r.steps)
      .set("wall_time_s", r.wall_time_s)
      .set("particle_steps_per_s", r.particles * double(r.steps) / r.wall_time_s);
  sc::set_run_status(s, r.status, r.health_failure);
  s.set("arrival_time_s", r.arrival_time_s)
      .set("exact_arrival_time_s", r.exact.arrival())
      .set("exact_solution", std::string(r.one_material ? "whole history (one material)"
                                                        : "first pulse only (two materials)"))
      .set("peak_velocity_m_per_s", r.peak_velocity)
      .set("l1_difference_from_elastic", r.l1_difference)
      .set("l1_window_s", r.l1_window_s)
      .set("longitudinal_speed_m_per_s", r.exact.cl)
      .set("probe_particles", r.probe_particles)
      .set("plateau_m_per_s", r.pullback.plateau)
      .set("first_minimum_m_per_s", r.pullback.minimum)
      .set("first_minimum_time_s", r.pullback.time_of_minimum)
      .set("spall_signal", spall);
  if (spall)
    s.set("pullback_m_per_s", r.pullback.pullback()).set("spall_stress_pa", r.spall_stress_pa);
  else
    s.set_null("pullback_m_per_s").set_null("spall_stress_pa");
  s.set("spall_plane_position_m", r.spall_plane_position_m)
      .set("broken_springs", r.broken_springs)
      .set("crack_length", cracks.json())
      .set("contact_searches", r.contact_searches)
      .set("max_damage", r.max_damage)
      .set("correction_fallbacks", r.correction_fallbacks)
      .set("halo_bytes_per_step", r.halo_bytes_per_step)
      .set("recovery", recovery)
      .set("gauges", gauges)
      .set("parameters", params);
  s.write(o.out + "/summary.json");
  const std::string arrival =
      std::isfinite(r.arrival_time_s)
          ? fmt::format("arrival {:.4e} s (exact {:.4e})", r.arrival_time_s, r.exact.arrival())
          : fmt::format("no arrival before the end (exact {:.4e} s)", r.exact.arrival());
  fmt::print(
      "particles {}  steps {}  wall {:.2f} s  {}  peak {:.2f} m/s  L1 difference from the "
      "elastic pulse {:.4f} over [0, {:.3e}] s\n",
      r.particles, r.steps, r.wall_time_s, arrival, r.peak_velocity, r.l1_difference,
      r.l1_window_s);
  if (spall)
    fmt::print(
        "plateau {:.1f} m/s  first minimum {:.1f} m/s  pullback {:.1f} m/s  spall stress "
        "{:.3f} GPa  spall plane {:.3f} mm from the free surface  broken springs {}\n",
        r.pullback.plateau, r.pullback.minimum, r.pullback.pullback(), r.spall_stress_pa * 1e-9,
        r.spall_plane_position_m * 1e3, r.broken_springs);
  else if (!std::isfinite(r.pullback.minimum))
    fmt::print("no spall signal: the run ends before the pulse has passed  broken springs {}\n",
               r.broken_springs);
  else
    fmt::print(
        "plateau {:.1f} m/s  no spall signal: the free surface falls to {:.1f} m/s and does not "
        "rise again  broken springs {}\n",
        r.pullback.plateau, r.pullback.minimum, r.broken_springs);
  fmt::print("wrote {}/\n", o.out);
  sc::report_stop("flyer_plate", r);
  return sc::exit_status(r.status);
}

/// Calls f(model) with material `name`: "elastic" (o.rho, o.E, o.nu), or a preset, a material
/// file or inline JSON whose model the set `Materials` holds.
template <class Materials, class F>
void visit_material(const Options& o, const std::string& name, F&& f) {
  if (name == "elastic") return f(m::make_elastic(o.rho, o.E, o.nu));
  sc::visit_material_in<Materials>(name, f, o.damage);
}

/// Throws (nothing allocated yet) if the scene needs more memory than the machine has free or
/// more particles or springs than 32-bit indices address; else prints the setup line.
inline void check_fits(const sc::FlyerPlateEstimate& est, int dim, double end_time, bool print) {
  const double avail = sc::available_memory_bytes();
  const std::string need = fmt::format("{:.4g} particles, {:.4g} springs, about {}", est.particles,
                                       est.entries, sc::human_bytes(est.bytes));
  if (avail > 0 && est.bytes > avail)
    throw shatter::ParameterError(fmt::format(
        "the scene needs {} and this machine has {} available (MemAvailable): not started; "
        "coarsen --spacing or shrink --width/--depth",
        need, sc::human_bytes(avail)));
  constexpr double max_index = 4294967295.0;  // particle and list indices are 32-bit
  if (est.particles > max_index || est.entries > max_index)
    throw shatter::ParameterError(
        fmt::format("the scene needs {}: more than the 2^32 - 1 particles or springs that 32-bit "
                    "indices address; not started",
                    need));
  if (!print) return;
  fmt::print("{}D: {} of {} available, dt ~{:.3e} s, ~{:.0f} steps to {:.3g} s\n", dim, need,
             sc::human_bytes(avail), est.dt, est.steps, end_time);
  std::fflush(stdout);
}

template <int Dim, class K, class F, class V = shatter::sph::MonaghanViscosity>
int by_material(const Options& o) {
  using S = Scheme<Dim, K, F, V>;
  // The material types are known only inside visit_material; there the bodies are added and
  // nothing else, so the estimate and the run are compiled once per scheme.
  const auto add_bodies = [&](shatter::Simulation<S>& sim, const sc::FlyerPlateConfig& cfg) {
    sc::PlateMaterials mats;
    using Set = typename S::Materials;
    visit_material<Set>(o, o.flyer(), [&](const auto& fm) {
      visit_material<Set>(o, o.target(), [&](const auto& tm) {
        mats = sc::add_flyer_plate_bodies(sim, cfg, fm, tm);
      });
    });
    return mats;
  };
  sc::CentreLineGauges<Dim> gauges(o, o.gauge_depths);
  StartLine start;
  sc::FlyerPlateEstimate est;
  {
    shatter::Simulation<S> probe;
    est = sc::estimate_flyer_plate(o, probe, add_bodies(probe, sc::probe_config(o)));
  }
  check_fits(est, Dim, o.end_time, o.rank == 0);
  shatter::Simulation<S> sim;
  const sc::PlateMaterials mats = add_bodies(sim, o);
#ifdef SHATTER_WITH_MPI
  // No two particles of a flyer-plate scene close faster than the impact velocity, so none moves
  // farther from where it started than v t_end; twice that, and a tenth more.
  sim.communication.halo_margin = o.halo_margin > 0 ? o.halo_margin : 2.2 * o.velocity * o.end_time;
#endif
  ob::Progress progress(o.end_time);
  ob::VtkSnapshots snapshots(o.out, "flyer_plate", o.snapshot_interval,
                             sc::vtk_format(o.vtk_format));
  ob::CrackSnapshots cracks(o.out, o.snapshot_interval, "cracks", sc::vtk_format(o.vtk_format));
  ob::Checkpoints checkpoints(o.plan);
  ob::PhaseProfileOutput phases(o.out + "/profile.json");
  const auto r = sc::run_flyer_plate_in(o, sim, mats, start, progress, snapshots, cracks, gauges,
                                        checkpoints, phases);
  if (sim.communication.rank() != 0) return sc::exit_status(r.status);  // rank 0 writes
  return write_outputs<Dim, sc::is_axisymmetric<S>>(o, r, est, sc::scheme_json<S>(),
                                                    sc::recovery_json(checkpoints, snapshots),
                                                    write_gauges(o, r, gauges), cracks);
}

template <int Dim, class F = shatter::formulation::Cartesian>
int by_kernel(const Options& o) {
  // The Riemann dissipation's kappa is normalised by the corrections, so its results do not
  // depend on the kernel (bench/README.md): it is compiled for the default kernel only.
  if (o.dissipation == "riemann")
    return by_material<Dim, shatter::kernel::WendlandC2, F, shatter::sph::RiemannDissipation>(o);
#ifndef SHATTER_FLYER_ONE_KERNEL
  if (o.kernel == "cubic-spline") return by_material<Dim, shatter::kernel::CubicSpline, F>(o);
  if (o.kernel == "wendland-c4") return by_material<Dim, shatter::kernel::WendlandC4, F>(o);
#endif
  return by_material<Dim, shatter::kernel::WendlandC2, F>(o);
}

/// by_kernel of each formulation, each in a translation unit of its own (run_1d.cpp, main.cpp,
/// run_axisymmetric.cpp, run_3d.cpp): the program builds in parallel, and no unit instantiates
/// more than four schemes.
int run_1d(const Options& o);
int run_2d(const Options& o);
int run_axisymmetric(const Options& o);
int run_3d(const Options& o);

/// The one place --dim is dispatched (a name, so that formulations such as "axisymmetric" can
/// join the numbers).
inline int by_dim(const Options& o) {
#ifndef SHATTER_FLYER_2D_ONLY
  if (o.dim == "1") return run_1d(o);
#ifndef SHATTER_FLYER_NO_3D
  if (o.dim == "3") return run_3d(o);
  if (o.dim == "axisymmetric") return run_axisymmetric(o);
#endif
#endif
  return run_2d(o);
}

}  // namespace flyer_program
