// SPDX-License-Identifier: MIT
// Drives one material point (a preset, a material file or inline JSON) along a strain path and
// writes its history and the model's strength envelopes as CSV; plot.py turns them into a PNG of
// sigma_eq against P. --export-material prints a material's file form (materials/*.json).
#include <fmt/format.h>
#include <fmt/os.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <string>

#include "common/material_file.hpp"
#include "common/options.hpp"
#include "common/run_record.hpp"
#include "shatter/material/material_point.hpp"
#include "shatter/material/presets.hpp"

namespace mat = shatter::material;

int main(int argc, char** argv) {
  CLI::App app{
      "Drive one material point along a prescribed strain path. The material is a preset, a\n"
      "material file (materials/README.md) or its JSON text.\n"
      "Writes OUT/material_point.csv (strain,pressure_pa,von_mises_pa,stress_xx_pa,damage,\n"
      "plastic_strain,bulking_pa,phase_fraction) and OUT/envelope.csv (pressure_pa,intact_pa,\n"
      "failed_pa); `/usr/bin/python3 plot.py OUT` draws OUT/material_point.png.\n"
      "strain: logarithmic (true) strain integrated from the rate of deformation, compression\n"
      "positive: axial ln(L0/L) for uniaxial-strain/stress, volumetric ln(rho/rho0) for\n"
      "hydrostatic, the simple-shear amount gamma for shear. Pressure compression positive,\n"
      "stress_xx tension positive, SI units."};
  std::string preset, path_name = "uniaxial-strain", out = "material_point_out", export_name;
  mat::PathOptions<double> opt;
  app.add_option("--material,--preset", preset,
                 "material: a preset, a material file or inline JSON; 'list' prints the presets")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) { return text == "list" ? "" : cases::material_error(text); },
          "MATERIAL"));
  app.add_option("--export-material", export_name,
                 "print the material's file form (JSON) under this name and exit")
      ->check(cases::given());
  app.add_option("--path", path_name, "uniaxial-strain | uniaxial-stress | hydrostatic | shear")
      ->check(CLI::IsMember({"uniaxial-strain", "uniaxial-stress", "hydrostatic", "shear"}));
  app.add_option("--strain-max", opt.strain_max, "peak |strain| of the loading leg (0, 2)")
      ->check(CLI::Range(1e-12, 2.0));
  app.add_flag("--unload", opt.unload, "return to zero strain after loading");
  app.add_flag("--tension", opt.tension, "load in tension (strain 0 -> -strain-max)");
  app.add_option("--strain-rate", opt.strain_rate, "|d strain/dt| [1/s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--steps", opt.steps, "steps per leg")->check(CLI::Range(1, 100000000));
  app.add_option("--out", out, "output folder (created)");
  CLI11_PARSE(app, argc, argv);

  if (preset == "list") {
    for (auto n : mat::presets::preset_names()) fmt::print("{}\n", n);
    return 0;
  }
  try {
    if (!export_name.empty()) {
      cases::visit_material(preset, [&](const auto& model) {
        fmt::print("{}\n", cases::material_json(model, export_name).dump(2));
      });
      return 0;
    }
    opt.path = mat::parse_strain_path(path_name);
    mat::validate(opt);
    cases::visit_material(preset, [&](const auto& model) {
      std::filesystem::create_directories(out);
      cases::write_run_json(out, app, argc, argv,
                            shatter::io::JsonObject().set("model", std::string(model.name())));
      const auto h = mat::drive(model, opt);
      auto csv = fmt::output_file((std::filesystem::path(out) / "material_point.csv").string());
      csv.print(
          "strain,pressure_pa,von_mises_pa,stress_xx_pa,damage,plastic_strain,bulking_pa,"
          "phase_fraction\n");
      double p_lo = 0, p_hi = 0;
      for (const auto& r : h) {
        csv.print("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", r.strain, r.pressure,
                  r.von_mises, r.stress_xx, r.damage, r.plastic_strain, r.bulking,
                  r.phase_fraction);
        p_lo = std::min(p_lo, r.pressure), p_hi = std::max(p_hi, r.pressure);
      }
      const double span = std::max(p_hi - p_lo, 1e6);
      auto env = fmt::output_file((std::filesystem::path(out) / "envelope.csv").string());
      env.print("pressure_pa,intact_pa,failed_pa\n");
      for (const auto& e : mat::envelopes(model, p_lo - 0.15 * span, p_hi + 0.15 * span, 400))
        env.print("{:.9g},{:.9g},{:.9g}\n", e.pressure, e.intact, e.failed);
      const auto& last = h.back();
      fmt::print("{} ({}) {}: {} rows -> {}/material_point.csv\n", preset, model.name(), path_name,
                 h.size(), out);
      fmt::print("end: strain {:.4g}, p {:.4g} GPa, sigma_eq {:.4g} GPa, damage {:.3g}\n",
                 last.strain, last.pressure / 1e9, last.von_mises / 1e9, last.damage);
    });
  } catch (const shatter::ParameterError& e) {
    fmt::print(stderr, "material_point: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "material_point: {}\n", e.what());
    return 1;
  }
  return 0;
}
