#pragma once
// A cell list over the points' own bounding box (cells of size ≥ the largest cutoff), for points
// that move without bound (the simulated body drifts along and towards the plate, fragments fly
// apart): the engine's Verlet list and the assembly reader's overlap check. Static points in a
// known box use geometry/cell_grid.hpp.
//
// The particles are sorted by cell key (stable: by index within a cell). While the box holds at
// most `dense_limit` cells (a compact body: a few cells per particle) a table gives each cell's
// start, so a row of three cells is two lookups; beyond it (fragments spread far apart) a binary
// search over the particles' keys finds the row, in O(N) memory whatever the spread. Both give the
// same candidates in the same order.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

class CellList {
 public:
  /// Bins `position` into cubic cells of edge `cell` (≥ the largest pair cutoff). The cell table
  /// is used while the bounding box has at most `dense_limit` cells (default: 8 per point + 4,096).
  void build(const Vec3Array& position, double cell, std::size_t dense_limit = kDefaultDenseLimit);
  static constexpr std::size_t kDefaultDenseLimit = ~std::size_t{0};
  /// Whether the last build made the cell table (for tests).
  bool dense() const { return !cell_start_.empty(); }
  /// Calls visit(i, j) once for every pair i < j in the same or adjacent cells, in increasing
  /// (i, j) order per i (deterministic).
  void for_each_candidate(const Vec3Array& position, const std::function<void(std::uint32_t, std::uint32_t)>& visit) const;

  /// The candidates of particle i with index > i, appended to out (unsorted).
  void candidates_above(const Vec3Array& position, std::uint32_t i, std::vector<std::uint32_t>& out) const;

 private:
  std::int64_t key_of(const Vec3& x) const;
  double cell_ = 1;
  Vec3 origin_ = Vec3::Zero();
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::int64_t> keys_;      // search: the sorted cell keys, one per particle; table: empty
  std::vector<std::uint32_t> order_;    // particle indices sorted by cell key
  std::vector<std::uint32_t> cell_start_;  // dense: order_ index of each cell's first particle (cells + 1); else empty
};

}  // namespace dembreak
