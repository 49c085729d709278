#pragma once
// A dense uniform cell grid over a fixed axis-aligned cube (the bounding box of the assembly
// sphere): pairs closer than a cutoff in O(N) for bounded density (cell side >= cutoff, half
// stencil of 13 neighbour cells). For points that stay in a known box: the packer (neighbour
// lists, final overlap check) and `bond`. The engine's moving body uses geometry/cell_list.hpp
// (docs/architecture.md, "Components").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "geometry/cell_sort.hpp"

namespace dembreak {

class CellGrid {
 public:
  /// Cells of side >= `cell_size` covering [-half_width, half_width]³ (points outside are clamped
  /// into the border cells, which keeps every pair test exact, only slower). At most about
  /// 2·`points` cells, so that memory stays O(N) for sparse point sets.
  CellGrid(double half_width, double cell_size, std::size_t points) : half_(half_width) {
    const double per_axis = std::floor(2 * half_width / cell_size);
    const double cap = std::ceil(std::cbrt(2.0 * static_cast<double>(std::max<std::size_t>(points, 1))));
    n_ = static_cast<std::int64_t>(std::clamp(per_axis, 1.0, cap));
    inv_side_ = static_cast<double>(n_) / (2 * half_width);
  }

  /// Sorts the points into cells (counting sort: stable, deterministic).
  void build(const Vec3Array& x) {
    cell_of_.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) cell_of_[i] = cell_index(x[i]);
    sort_into_cells(cell_of_, static_cast<std::size_t>(n_ * n_ * n_), start_, members_);
  }

  /// Calls fn(j) for every point j in the 27 cells around `p`.
  template <class Fn>
  void for_each_near(const Vec3& p, Fn&& fn) const {
    const std::int64_t cx = axis(p.x()), cy = axis(p.y()), cz = axis(p.z());
    for (std::int64_t ax = std::max<std::int64_t>(0, cx - 1); ax <= std::min(n_ - 1, cx + 1); ++ax)
      for (std::int64_t ay = std::max<std::int64_t>(0, cy - 1); ay <= std::min(n_ - 1, cy + 1); ++ay)
        for (std::int64_t az = std::max<std::int64_t>(0, cz - 1); az <= std::min(n_ - 1, cz + 1); ++az) {
          const auto c = static_cast<std::size_t>((ax * n_ + ay) * n_ + az);
          for (auto k = start_[c]; k < start_[c + 1]; ++k) fn(static_cast<std::size_t>(members_[static_cast<std::size_t>(k)]));
        }
  }

  /// Calls fn(i, j), i < j, once for every pair in the same or adjacent cells (a superset of the
  /// pairs closer than the cell side); the caller tests the distance. Half stencil: each cell
  /// against itself and its 13 forward neighbours; the call order depends only on the points.
  template <class Fn>
  void for_each_candidate(Fn&& fn) const {
    static constexpr int forward[13][3] = {{0, 0, 1},  {0, 1, -1}, {0, 1, 0},  {0, 1, 1},  {1, -1, -1},
                                           {1, -1, 0}, {1, -1, 1}, {1, 0, -1}, {1, 0, 0},  {1, 0, 1},
                                           {1, 1, -1}, {1, 1, 0},  {1, 1, 1}};
    for (std::int64_t cx = 0; cx < n_; ++cx)
      for (std::int64_t cy = 0; cy < n_; ++cy)
        for (std::int64_t cz = 0; cz < n_; ++cz) {
          const auto c = static_cast<std::size_t>((cx * n_ + cy) * n_ + cz);
          const auto begin = start_[c], end = start_[c + 1];
          if (begin == end) continue;
          for (auto a = begin; a < end; ++a)
            for (auto b = a + 1; b < end; ++b) call(fn, a, b);
          for (const auto& o : forward) {
            const std::int64_t ax = cx + o[0], ay = cy + o[1], az = cz + o[2];
            if (ax < 0 || ax >= n_ || ay < 0 || ay >= n_ || az < 0 || az >= n_) continue;
            const auto c2 = static_cast<std::size_t>((ax * n_ + ay) * n_ + az);
            for (auto a = begin; a < end; ++a)
              for (auto b = start_[c2]; b < start_[c2 + 1]; ++b) call(fn, a, b);
          }
        }
  }

 private:
  template <class Fn>
  void call(Fn& fn, std::int64_t a, std::int64_t b) const {
    const auto i = static_cast<std::size_t>(members_[static_cast<std::size_t>(a)]);
    const auto j = static_cast<std::size_t>(members_[static_cast<std::size_t>(b)]);
    if (i < j)
      fn(i, j);
    else
      fn(j, i);
  }
  std::int64_t axis(double v) const {
    const auto c = static_cast<std::int64_t>(std::floor((v + half_) * inv_side_));
    return std::clamp<std::int64_t>(c, 0, n_ - 1);
  }
  std::int64_t cell_index(const Vec3& p) const { return (axis(p.x()) * n_ + axis(p.y())) * n_ + axis(p.z()); }

  double half_;
  std::int64_t n_ = 1;
  double inv_side_ = 1;
  std::vector<std::int64_t> start_;
  std::vector<std::int64_t> cell_of_;
  std::vector<std::int32_t> members_;
};

/// Calls fn(i, j, distance) for every pair i < j with |xi − xj| ≤ reach(i, j), where reach never
/// exceeds `max_reach` (exact for any points; O(N) when they lie in [-half_width, half_width]³ at
/// bounded density).
template <class Reach, class Fn>
void for_each_pair_within(const Vec3Array& x, double half_width, double max_reach, Reach&& reach, Fn&& fn) {
  if (x.size() < 2) return;
  CellGrid grid(half_width, max_reach, x.size());
  grid.build(x);
  grid.for_each_candidate([&](std::size_t i, std::size_t j) {
    const double r = reach(i, j);
    const double d2 = (x[i] - x[j]).squaredNorm();
    if (d2 > r * r * (1 + 1e-9)) return;  // cheap reject; the exact test is on the distance
    const double d = std::sqrt(d2);
    if (d <= r) fn(i, j, d);
  });
}

}  // namespace dembreak
