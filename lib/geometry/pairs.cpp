#include "geometry/pairs.hpp"

#include <algorithm>

#include "geometry/cell_grid.hpp"

namespace dembreak {

std::vector<std::array<std::int64_t, 2>> pairs_within(const Vec3Array& x, const std::vector<double>& r, double eta) {
  std::vector<std::array<std::int64_t, 2>> pairs;
  if (x.size() < 2) return pairs;
  double half = 0, r_max = 0;
  for (const auto& p : x) half = std::max(half, p.cwiseAbs().maxCoeff());
  for (double ri : r) r_max = std::max(r_max, ri);
  for_each_pair_within(
      x, half > 0 ? half : 1.0, 2 * eta * r_max, [&](std::size_t i, std::size_t j) { return eta * (r[i] + r[j]); },
      [&](std::size_t i, std::size_t j, double) {
        pairs.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
      });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

double mean_coordination(std::size_t pairs, std::size_t points) {
  if (points == 0) return 0;
  return 2 * (static_cast<double>(pairs) / static_cast<double>(points));
}

}  // namespace dembreak
