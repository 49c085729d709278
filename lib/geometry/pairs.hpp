#pragma once
// Pairs of spheres in contact range: the rule that forms the bonds (paper §2.3) and the
// coordination `pack` reports, in one place so that both count the same pairs.
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

/// Every pair i < j with |x_i − x_j| ≤ eta (r_i + r_j), sorted by (i, j). O(N) through the cell
/// grid over the points' bounding cube.
std::vector<std::array<std::int64_t, 2>> pairs_within(const Vec3Array& x, const std::vector<double>& r, double eta);

/// Mean coordination 2M/N of `pairs` pairs among `points` points (0 when there are none).
double mean_coordination(std::size_t pairs, std::size_t points);

}  // namespace dembreak
