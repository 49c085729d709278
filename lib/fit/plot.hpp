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

/// gnuplot does not report a failed write (a full disk): throws RunError naming `target` unless
/// `path` is a whole PNG (ends with its IEND chunk) or SVG (ends with </svg>).
void check_figure_complete(const std::string& path, const std::string& target, bool svg);

}  // namespace dembreak::fit
