#include "geometry/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "geometry/cell_sort.hpp"

namespace dembreak {

std::int64_t CellList::key_of(const Vec3& x) const {
  const auto c = ((x - origin_) / cell_).array().floor().cast<std::int64_t>();
  return (c[2] * ny_ + c[1]) * nx_ + c[0];
}

void CellList::build(const Vec3Array& position, double cell, std::size_t dense_limit) {
  cell_ = cell;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (position.empty()) lo = hi = Vec3::Zero();
  // At least one empty cell of margin on every side, so that neighbour keys never wrap and the
  // cell table's rows stay inside it: two cells below, since (lo − (lo − c))/c may round to just
  // under 1 and put the lowest point in cell 0.
  origin_ = lo - Vec3::Constant(2 * cell_);
  auto cells_along = [&](int a) { return std::floor((hi[a] - origin_[a]) / cell_) + 2; };
  nx_ = static_cast<std::int64_t>(cells_along(0));
  ny_ = static_cast<std::int64_t>(cells_along(1));
  const std::size_t n = position.size();
  if (dense_limit == kDefaultDenseLimit) dense_limit = 8 * n + 4096;
  // In double first: a box of far-flung fragments can hold more cells than an int64 counts.
  const double cells = cells_along(0) * cells_along(1) * cells_along(2);
  std::vector<std::int64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = key_of(position[i]);
  if (cells <= static_cast<double>(dense_limit)) {
    // Stable, so by index within a cell, as the sort below; the rows are found in the table.
    sort_into_cells(key, static_cast<std::size_t>(cells), cell_start_, order_);
    keys_.clear();
    return;
  }
  cell_start_.clear();
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  keys_.resize(n);
  for (std::size_t k = 0; k < n; ++k) keys_[k] = key[order_[k]];
}

void CellList::candidates_above(const Vec3Array& position, std::uint32_t i, std::vector<std::uint32_t>& out) const {
  const std::int64_t k = key_of(position[i]);
  for (std::int64_t dz = -1; dz <= 1; ++dz)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      // The three cells dx = −1, 0, 1 are consecutive keys: one binary search per row.
      const std::int64_t first = k + (dz * ny_ + dy) * nx_ - 1;
      std::size_t from, to;
      if (!cell_start_.empty()) {
        from = cell_start_[static_cast<std::size_t>(first)];
        to = cell_start_[static_cast<std::size_t>(first) + 3];
      } else {
        from = static_cast<std::size_t>(std::lower_bound(keys_.begin(), keys_.end(), first) - keys_.begin());
        to = static_cast<std::size_t>(std::upper_bound(keys_.begin() + static_cast<std::ptrdiff_t>(from), keys_.end(), first + 2) -
                                      keys_.begin());
      }
      for (std::size_t e = from; e < to; ++e) {
        const std::uint32_t j = order_[e];
        if (j > i) out.push_back(j);
      }
    }
}

void CellList::for_each_candidate(const Vec3Array& position,
                                  const std::function<void(std::uint32_t, std::uint32_t)>& visit) const {
  std::vector<std::uint32_t> near;
  for (std::uint32_t i = 0; i < position.size(); ++i) {
    near.clear();
    candidates_above(position, i, near);
    std::sort(near.begin(), near.end());
    for (auto j : near) visit(i, j);
  }
}

}  // namespace dembreak
