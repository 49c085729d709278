#include "analysis/size_distribution.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/errors.hpp"

namespace dembreak {
namespace {
/// m / m0 for a sum m of fragment masses: the fragments partition the particles, so m ≤ m0 up to
/// rounding (m and m0 are summed in different orders, and all debris gives m = m0 ± a few ulp).
/// An excess within 1e-12 is that rounding and gives 1; a larger one is returned as it is, for
/// the readers' range checks to report.
double mass_fraction(double m, double m0) {
  const double f = m / m0;
  return f > 1 && f <= 1 + 1e-12 ? 1.0 : f;
}
}  // namespace

std::vector<SizePoint> cumulative_undersize(std::span<const double> size_ratio, std::span<const double> mass,
                                            double initial_mass) {
  if (size_ratio.size() != mass.size())
    throw InputError("size distribution: " + std::to_string(size_ratio.size()) + " sizes but " +
                     std::to_string(mass.size()) + " masses");
  std::vector<std::size_t> order(size_ratio.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return size_ratio[a] < size_ratio[b]; });
  std::vector<SizePoint> out;
  double sum = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    sum += mass[order[k]];
    const double x = size_ratio[order[k]];
    // Fragments of equal size make one step of the curve.
    if (k + 1 < order.size() && size_ratio[order[k + 1]] == x) continue;
    out.push_back({x, mass_fraction(sum, initial_mass)});
  }
  return out;
}

double breakage_ratio(std::span<const double> size_ratio, std::span<const double> mass, double initial_mass,
                      double cut) {
  double debris = 0;
  for (std::size_t k = 0; k < size_ratio.size(); ++k)
    if (size_ratio[k] < cut) debris += mass[k];
  return mass_fraction(debris, initial_mass);
}

}  // namespace dembreak
