// SPDX-License-Identifier: MIT
// Flyer-plate spall test (chapter section 7.4, figs. 7.11-7.12): SiC flyer on a SiC target at
// 148 m/s, 1D (uniaxial strain) or 2D plane strain, JH-1 with pseudo-springs by default. Writes
// the target's free-surface velocity, energies, a summary with the spall figures, the final
// damage field and VTK snapshots; plot.py draws them over the exact elastic pulse.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <filesystem>

#include <shatter/bond/rules.hpp>
#include <shatter/io/csv.hpp>
#include <shatter/io/json.hpp>
#include <shatter/kernel/cubic_spline.hpp>
#include <shatter/kernel/wendland_c2.hpp>
#include <shatter/kernel/wendland_c4.hpp>
#include <shatter/material/presets.hpp>
#include <shatter/observe/output.hpp>
#include <shatter/version.hpp>

#include "common/options.hpp"
#include "flyer_plate/case.hpp"

namespace sc = cases;
namespace ob = shatter::observe;

namespace {

struct Options {
  sc::FlyerPlateConfig cfg;
  std::string material = "sic-jh1", kernel = "wendland-c2", out = "out/flyer_plate";
  std::string damage = "on";
  int dim = 1, threads = 0;
  double rho = 3215.0, E = 449e9, nu = 0.16;  // SiC (chapter section 7.4)
  double snapshot_interval = 0.25e-6;
};

namespace m = shatter::material;
// Every material type a preset can have, so one scheme per (dimension, kernel) serves them all;
// each body's update runs on its concrete type, unused types cost an empty loop.
template <int Dim, class K>
struct Scheme : shatter::SchemeDefaults<Dim> {
  using Kernel = K;
  using Bonds = shatter::bond::PseudoSpring<shatter::bond::MeanDamage>;
  using Materials =
      m::Set<m::Elastic<m::Linear<double>>, m::JH1<m::Polynomial<double>>,
             m::JH2<m::Polynomial<double>>, m::JHB<m::Polynomial<double>>,
             m::JohnsonCook<m::MieGruneisen<double>>, m::JohnsonCook<m::Linear<double>>>;
};

template <int Dim, class K, class Model>
int run(const Options& o, const Model& model) {
  ob::Progress progress(o.cfg.end_time);
  ob::VtkSnapshots snapshots(o.out, "flyer_plate", o.snapshot_interval);
  const auto r = sc::run_flyer_plate<Scheme<Dim, K>>(o.cfg, model, progress, snapshots);

  shatter::io::write_csv(o.out + "/free_surface_velocity.csv", {"time_s", "velocity_m_per_s"},
                         {r.time, r.velocity});
  // The exact elastic solution, sampled finely and at both sides of every jump, for the plot.
  std::vector<double> te, ve;
  const double t_end = o.cfg.end_time;
  for (int k = 0; k <= 2000; ++k) te.push_back(t_end * k / 2000.0);
  for (double s : r.exact.jumps(0.0, t_end)) {
    te.push_back(s * (1 - 1e-9));
    te.push_back(s);
  }
  std::sort(te.begin(), te.end());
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
    shatter::io::write_csv(o.out + "/final_state.csv", h, fs);
  }
  for (double s : te) ve.push_back(r.exact.velocity(s));
  shatter::io::write_csv(o.out + "/exact_elastic.csv", {"time_s", "velocity_m_per_s"}, {te, ve});

  const std::string u = Dim == 1 ? "J_per_m2" : Dim == 2 ? "J_per_m" : "J";
  std::vector<std::vector<double>> cols(6);
  for (const auto& e : r.energies) {
    for (auto [k, v] : {std::pair{0, e.time},
                        {1, e.kinetic},
                        {2, e.internal},
                        {3, e.contact},
                        {4, e.plastic_work},
                        {5, e.total()}})
      cols[k].push_back(v);
  }
  shatter::io::write_csv(o.out + "/energies.csv",
                         {"time_s", "kinetic_" + u, "internal_" + u, "contact_" + u,
                          "plastic_work_" + u, "total_" + u},
                         cols);

  shatter::io::JsonObject params;
  params.set("material", o.material)
      .set("damage", o.damage)
      .set("dim", Dim)
      .set("kernel", o.kernel)
      .set("velocity_m_per_s", o.cfg.velocity)
      .set("flyer_thickness_m", o.cfg.flyer_thickness)
      .set("target_thickness_m", o.cfg.target_thickness)
      .set("width_m", o.cfg.width)
      .set("spacing_m", o.cfg.spacing)
      .set("h_ratio", o.cfg.h_ratio)
      .set("end_time_s", o.cfg.end_time)
      .set("alpha", o.cfg.alpha)
      .set("beta", o.cfg.beta)
      .set("cfl", o.cfg.cfl)
      .set("contact_kappa", o.cfg.contact_kappa)
      .set("density_kg_per_m3", double(model.reference_density()))
      .set("threads", shatter::thread_count());
  if (o.material == "elastic") params.set("youngs_modulus_pa", o.E).set("poisson_ratio", o.nu);
  shatter::io::JsonObject s;
  s.set("shatter_version", std::string(shatter::version_string))
      .set("scheme", cases::scheme_json<Scheme<Dim, K>>())
      .set("particles", r.particles)
      .set("steps", r.steps)
      .set("wall_time_s", r.wall_time_s)
      .set("particle_steps_per_s", r.particles * double(r.steps) / r.wall_time_s)
      .set("arrival_time_s", r.arrival_time_s)
      .set("exact_arrival_time_s", r.exact.arrival())
      .set("peak_velocity_m_per_s", r.peak_velocity)
      .set("l1_error_vs_elastic", r.l1_error)
      .set("l1_window_s", r.l1_window_s)
      .set("longitudinal_speed_m_per_s", r.exact.cl)
      .set("probe_particles", r.probe_particles)
      .set("plateau_m_per_s", r.pullback.plateau)
      .set("first_minimum_m_per_s", r.pullback.minimum)
      .set("first_minimum_time_s", r.pullback.time_of_minimum)
      .set("spall_signal", r.pullback.recovered)
      .set("pullback_m_per_s", r.pullback.pullback())
      .set("spall_stress_pa", r.spall_stress_pa)
      .set("spall_plane_position_m", r.spall_plane_position_m)
      .set("broken_springs", r.broken_springs)
      .set("contact_searches", r.contact_searches)
      .set("max_damage", r.max_damage)
      .set("correction_fallbacks", r.correction_fallbacks)
      .set("parameters", params);
  s.write(o.out + "/summary.json");
  fmt::print(
      "particles {}  steps {}  wall {:.2f} s  arrival {:.4e} s (exact {:.4e})  "
      "peak {:.2f} m/s  L1 vs elastic {:.4f} over [0, {:.3e}] s\n",
      r.particles, r.steps, r.wall_time_s, r.arrival_time_s, r.exact.arrival(), r.peak_velocity,
      r.l1_error, r.l1_window_s);
  if (r.pullback.recovered)
    fmt::print(
        "plateau {:.1f} m/s  first minimum {:.1f} m/s  pullback {:.1f} m/s  spall stress "
        "{:.3f} GPa  spall plane {:.3f} mm from the free surface  broken springs {}\n",
        r.pullback.plateau, r.pullback.minimum, r.pullback.pullback(), r.spall_stress_pa * 1e-9,
        r.spall_plane_position_m * 1e3, r.broken_springs);
  else
    fmt::print(
        "plateau {:.1f} m/s  no spall signal: the free surface falls to {:.1f} m/s and does not "
        "rise again  broken springs {}\n",
        r.pullback.plateau, r.pullback.minimum, r.broken_springs);
  fmt::print("wrote {}/\n", o.out);
  return 0;
}

template <int Dim, class K>
int by_material(const Options& o) {
  if (o.material == "elastic") return run<Dim, K>(o, m::make_elastic(o.rho, o.E, o.nu));
  int rc = 0;
  m::presets::visit_preset(
      o.material, [&](const auto& model) { rc = run<Dim, K>(o, model); }, o.damage == "on");
  return rc;
}

template <int Dim>
int by_kernel(const Options& o) {
  if (o.kernel == "cubic-spline") return by_material<Dim, shatter::kernel::CubicSpline>(o);
  if (o.kernel == "wendland-c4") return by_material<Dim, shatter::kernel::WendlandC4>(o);
  return by_material<Dim, shatter::kernel::WendlandC2>(o);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Flyer-plate impact on SiC (pseudo-spring SPH, shatter). SI units throughout."};
  std::vector<std::string> materials{"elastic"};
  for (auto n : m::presets::preset_names()) materials.emplace_back(n);
  app.add_option("--material", o.material,
                 "Material of flyer and target: elastic (SiC, E 449 GPa, nu 0.16) or a preset of "
                 "material_point (sic-jh1 is the chapter's table 7.1)")
      ->check(CLI::IsMember(materials))
      ->capture_default_str();
  app.add_option("--damage", o.damage,
                 "on: damage, tensile failure and spring breaking; off: the whole failure "
                 "algorithm switched off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--dim", o.dim, "1 (uniaxial strain) or 2 (plane strain)")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  app.add_option("--velocity", o.cfg.velocity, "Impact velocity [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--flyer-thickness", o.cfg.flyer_thickness, "Flyer thickness w [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--target-thickness", o.cfg.target_thickness, "Target thickness [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--width", o.cfg.width, "Plate width in 2D [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--spacing", o.cfg.spacing, "Particle spacing [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  // Defaults from bench/accuracy_vs_time (bench/README.md): on the 2D error-against-time Pareto
  // front every point has h/s = 1.5 and, for the elastic pulse, alpha = beta = 0.5; Wendland C2
  // is within 0.2% of the cubic spline there and free of the pairing instability.
  o.cfg.h_ratio = 1.5;
  app.add_option("--h-ratio", o.cfg.h_ratio, "Smoothing length / spacing")
      ->check(CLI::Range(0.5, 4.0))
      ->capture_default_str();
  app.add_option("--kernel", o.kernel, "Smoothing kernel")
      ->check(CLI::IsMember({"cubic-spline", "wendland-c2", "wendland-c4"}))
      ->capture_default_str();
  app.add_option("--end-time", o.cfg.end_time, "End time [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--alpha", o.cfg.alpha,
                 "Monaghan viscosity alpha [default: 0.5 elastic, 1 with a failure model]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--beta", o.cfg.beta,
                 "Monaghan viscosity beta [default: 0.5 elastic, 1 with a failure model]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--contact-kappa", o.cfg.contact_kappa,
                 "Penalty contact stiffness, in units of the longitudinal modulus per spacing")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--cfl", o.cfg.cfl, "Courant number")
      ->check(CLI::Range(1e-3, 1.0))
      ->capture_default_str();
  app.add_option("--snapshot-interval", o.snapshot_interval, "VTK snapshot interval [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--out", o.out, "Output directory")->capture_default_str();
  app.add_option("--threads", o.threads, "OpenMP threads (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // The elastic pulse is most accurate at alpha = beta = 0.5; a brittle model needs 1: with 0.5
  // the ringing behind the fronts fails the ceramic before the release waves meet (pullback
  // 22 m/s instead of 36, bench/README.md).
  const double visc = o.material == "elastic" ? 0.5 : 1.0;  // the same with damage off
  if (!app.count("--alpha")) o.cfg.alpha = visc;
  if (!app.count("--beta")) o.cfg.beta = visc;
  return cases::guarded("flyer_plate", [&] {
    o.cfg.validate(o.dim);
    std::filesystem::create_directories(o.out);
    shatter::set_thread_count(o.threads);
    return o.dim == 1 ? by_kernel<1>(o) : by_kernel<2>(o);
  });
}
