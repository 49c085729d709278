#include "geometry/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dembreak {

std::int64_t CellList::key_of(const Vec3& x) const {
  const auto c = ((x - origin_) / cell_).array().floor().cast<std::int64_t>();
  return (c[2] * ny_ + c[1]) * nx_ + c[0];
}

void CellList::build(const Vec3Array& position, double cell) {
  cell_ = cell;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (position.empty()) lo = hi = Vec3::Zero();
  // One empty cell of margin on every side so that neighbour keys never wrap.
  origin_ = lo - Vec3::Constant(cell_);
  nx_ = static_cast<std::int64_t>(std::floor((hi[0] - origin_[0]) / cell_)) + 2;
  ny_ = static_cast<std::int64_t>(std::floor((hi[1] - origin_[1]) / cell_)) + 2;
  const std::size_t n = position.size();
  keys_.resize(n);
  order_.resize(n);
  std::vector<std::int64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = key_of(position[i]);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  for (std::size_t k = 0; k < n; ++k) keys_[k] = key[order_[k]];
}

void CellList::candidates_above(const Vec3Array& position, std::uint32_t i, std::vector<std::uint32_t>& out) const {
  const std::int64_t k = key_of(position[i]);
  for (std::int64_t dz = -1; dz <= 1; ++dz)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      // The three cells dx = −1, 0, 1 are consecutive keys: one binary search per row.
      const std::int64_t first = k + (dz * ny_ + dy) * nx_ - 1;
      auto it = std::lower_bound(keys_.begin(), keys_.end(), first);
      for (; it != keys_.end() && *it <= first + 2; ++it) {
        const std::uint32_t j = order_[static_cast<std::size_t>(it - keys_.begin())];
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
