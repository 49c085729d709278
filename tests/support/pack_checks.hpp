#pragma once
// Shared by the pack tests (tests/unit/pack_*.cpp, slow_pack_paper.cpp): assembly parameters built in
// code, and the independent checks of a packing (docs/tools/pack.md): the Kolmogorov–Smirnov
// statistic of the radii against uniform and a brute-force overlap scan.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pack/pack.hpp"

namespace dembreak::test {

/// Parameters for pack of `shape` at solid fraction `phi`, radii uniform on [r_min, r_max] (by default
/// the paper's 1.15–1.71 mm), seed 1; the caller sets the size (radius, or diameter and height).
inline AssemblyParams uniform_assembly(const std::string& shape, double phi, double r_min = 1.15e-3,
                                       double r_max = 1.71e-3) {
  AssemblyParams a;
  a.shape = shape;
  a.radius_distribution = "uniform";
  a.particle_radius_min = r_min;
  a.particle_radius_max = r_max;
  a.solid_fraction = phi;
  a.seed = 1;
  return a;
}

/// Kolmogorov–Smirnov statistic D = sup |F_n(r) − F(r)| against uniform on [lo, hi].
inline double ks_uniform(std::vector<double> r, double lo, double hi) {
  std::sort(r.begin(), r.end());
  const double n = static_cast<double>(r.size());
  double d = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double f = std::clamp((r[i] - lo) / (hi - lo), 0.0, 1.0);
    d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}

/// Asymptotic critical value of D at level alpha: sqrt(−ln(alpha/2) / 2) / sqrt(n) (the exact
/// distribution is within 1 % of it for n ≥ 80).
inline double ks_critical(std::size_t n, double alpha) {
  return std::sqrt(-0.5 * std::log(alpha / 2)) / std::sqrt(static_cast<double>(n));
}

/// Brute-force largest overlap rA + rB − |xA − xB| over all pairs.
inline double brute_max_overlap(const Packing& p) {
  double worst = 0;
  for (std::size_t i = 0; i < p.radius.size(); ++i)
    for (std::size_t j = i + 1; j < p.radius.size(); ++j)
      worst = std::max(worst, p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm());
  return worst;
}

}  // namespace dembreak::test
