// fit-master-curve: the Vogel–Peukert breakage master curve (Eq. 26) of the equivalent velocity
// (Eq. 25) from many psd.json files (docs/tools/fit-master-curve.md, docs/physics.md).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli/tool.hpp"
#include "fit/master_curve_json.hpp"
#include "fit/plot.hpp"
#include "fit/psd_cases.hpp"
#include "io/atomic_file.hpp"

using namespace dembreak;

int main(int argc, char** argv) {
  cli::Tool tool("fit-master-curve",
                 "Fit the Vogel-Peukert breakage master curve (Eq. 26): f_Mat and W_min on the normal impacts, then "
                 "psi of the equivalent velocity (Eq. 25) on the oblique ones");
  std::vector<std::string> inputs;
  tool.app().add_option("psd", inputs, "psd.json files from size-distribution, one per impact case")->type_name("PSD...");
  tool.add_output_option("master-curve.json to write");
  std::optional<double> size, impact_number, fixed_psi;
  bool joint = false;
  std::vector<std::string> plots;
  fit::SolverOptions solver;
  auto& app = tool.app();
  app.add_option("--size", size, "Particle size x of Eq. 26 in m (default: particle_size of the inputs, which must agree)")
      ->type_name("X");
  app.add_option("--impact-number", impact_number, "Impact number k of Eq. 26 (default: impact_number of the inputs)")
      ->type_name("K");
  app.add_option("--fix-psi", fixed_psi, "Use this psi instead of fitting it on the oblique cases")->type_name("PSI");
  app.add_flag("--joint", joint, "Also fit f_Mat, W_min and psi together on all cases (reported as 'joint')");
  app.add_option("--plot", plots,
                 "Also draw breakage ratio vs v_eq with the fitted curve (paper Fig. 20) with gnuplot; PNG, or SVG "
                 "when FILE ends in .svg (repeatable)")
      ->type_name("FILE.png|FILE.svg")
      ->take_all()
      ->allow_extra_args(false);
  app.add_option("--max-iterations", solver.max_iterations, "Iteration limit of each least-squares fit")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  tool.name_parameter("fixed_psi", "--fix-psi");

  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const fit::PsdInputs in = fit::read_psd_files(inputs, size, impact_number);
    const fit::MasterCurveFit result =
        fit::fit_master_curve(in.cases, {in.size, in.impact_number, fixed_psi, joint, solver});
    Provenance prov = make_provenance(tool.name(), tool.command_line(), nullptr);
    prov.parameters["inputs"] = inputs;
    const auto doc = fit::master_curve_json(result, in.cases, prov);

    std::vector<std::unique_ptr<AtomicFile>> figures;  // figures and JSON appear only when all succeeded
    for (const auto& plot : plots) {
      figures.push_back(std::make_unique<AtomicFile>(plot));
      const bool svg = plot.size() >= 4 && plot.compare(plot.size() - 4, 4, ".svg") == 0;
      fit::run_gnuplot(std::string("fmt = '") + (svg ? "svg" : "png") + "'\n" +
                       fit::master_curve_plot_script(result, in.cases, figures.back()->temp_path()));
    }
    write_text_atomic(tool.output(), doc.dump(2) + "\n");  // NaN/inf (undetermined) are written as null
    for (auto& f : figures) f->commit();

    for (const auto& w : result.warnings) std::cerr << tool.name() << ": warning: " << w << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "%zu cases, f_Mat %.4g ± %.2g kg/(J m), W_min %.4g ± %.2g J/kg (v_th %.3g m/s), |psi| %.3g%s, R² %.3f, %.2f s",
                  in.cases.size(), result.model.f_mat, result.normal.standard_error("f_mat"), result.model.w_min,
                  result.normal.standard_error("w_min"), result.threshold_velocity, result.psi,
                  result.psi_fixed ? " (fixed)" : "", result.r_squared_master, cli::seconds_since(start));
    cli::summary(tool.name(), line);
  });
}
