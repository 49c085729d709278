#pragma once
// Fragment size distribution and breakage ratio (paper §4.2.2, Figs 17–18; docs/physics.md, "Analysis").
#include <array>
#include <span>
#include <vector>

namespace dembreak {

struct SizePoint {
  double size_ratio;                // l / l0 = D2 / l0
  double cumulative_mass_fraction;  // mass of fragments with size ratio ≤ this, / initial mass
};

/// The cumulative mass fraction undersize (Fig. 17): one point per distinct size ratio, ascending.
/// `size_ratio` and `mass` are per fragment; `initial_mass` the assembly's mass.
std::vector<SizePoint> cumulative_undersize(std::span<const double> size_ratio, std::span<const double> mass,
                                            double initial_mass);

/// Breakage ratio = mass of the debris, fragments with size ratio < `cut`, / initial mass.
double breakage_ratio(std::span<const double> size_ratio, std::span<const double> mass, double initial_mass,
                      double cut);

/// The cuts of psd.json's `breakage_ratio_at_cut` (docs/file-formats.md).
inline constexpr std::array<double, 6> standard_debris_cuts{0.05, 0.1, 0.2, 0.3, 0.5, 0.8};

}  // namespace dembreak
