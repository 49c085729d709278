// fit-master-curve: the Vogel–Peukert breakage master curve (Eq. 26) of the equivalent velocity
// (Eq. 25) from many psd.json files (docs/tools/fit-master-curve.md, docs/physics.md).
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include "cli/tool.hpp"
#include "fit/run_fit_master_curve.hpp"

using namespace dembreak;

int main(int argc, char** argv) {
  cli::Tool tool("fit-master-curve",
                 "Fit the Vogel-Peukert breakage master curve (Eq. 26): f_Mat and W_min on the normal impacts, then "
                 "psi of the equivalent velocity (Eq. 25) on the oblique ones");
  fit::MasterCurveRequest rq;
  tool.app().add_option("psd", rq.inputs, "psd.json files from size-distribution, one per impact case")->type_name("PSD...");
  tool.add_output_option("master-curve.json to write");
  auto& app = tool.app();
  app.add_option("--size", rq.size, "Particle size x of Eq. 26 in m (default: particle_size of the inputs, which must agree)")
      ->type_name("X");
  app.add_option("--impact-number", rq.impact_number, "Impact number k of Eq. 26 (default: impact_number of the inputs)")
      ->type_name("K");
  app.add_option("--fix-psi", rq.fixed_psi, "Use this psi instead of fitting it on the oblique cases")->type_name("PSI");
  app.add_flag("--joint", rq.joint, "Also fit f_Mat, W_min and psi together on all cases (reported as 'joint')");
  app.add_option("--plot", rq.plots,
                 "Also draw breakage ratio vs v_eq with the fitted curve (paper Fig. 20) with gnuplot; PNG, or SVG "
                 "when FILE ends in .svg (repeatable)")
      ->type_name("FILE.png|FILE.svg")
      ->take_all()
      ->allow_extra_args(false);
  app.add_option("--max-iterations", rq.solver.max_iterations, "Iteration limit of each least-squares fit")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  tool.name_parameter("fixed_psi", "--fix-psi");

  tool.also_writes([&] { return rq.plots; });

  return tool.run_summarised(argc, argv, [&] {
    rq.output = tool.output();
    rq.command_line = tool.command_line();
    const fit::MasterCurveReport r = fit::run_fit_master_curve(rq);
    const fit::MasterCurveFit& result = r.fit;
    for (const auto& w : result.warnings) std::cerr << tool.name() << ": warning: " << w << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "%zu cases, f_Mat %.4g ± %.2g kg/(J m), W_min %.4g ± %.2g J/kg (v_th %.3g m/s), |psi| %.3g%s, R² %.3f",
                  r.cases, result.model.f_mat, result.normal.standard_error("f_mat"), result.model.w_min,
                  result.normal.standard_error("w_min"), result.threshold_velocity, result.psi,
                  result.psi_fixed ? " (fixed)" : "", result.r_squared_master);
    return std::string(line);
  });
}
