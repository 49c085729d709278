#pragma once
// The master-curve figure (the paper's Fig. 20) through gnuplot: pipelines/plot_master_curve.gp,
// embedded at build time, behind the fitted data as gnuplot data blocks.
#include <span>
#include <string>

#include "fit/master_curve.hpp"

namespace dembreak::fit {

/// The complete gnuplot script that draws `fit` and `cases` into `png_path` (pure: no I/O).
std::string master_curve_plot_script(const MasterCurveFit& fit, std::span<const ImpactCase> cases,
                                     const std::string& png_path);

/// Runs gnuplot (found on PATH) on `script`. RunError when gnuplot is missing or fails (its
/// messages are in the error text).
void run_gnuplot(const std::string& script);

}  // namespace dembreak::fit
