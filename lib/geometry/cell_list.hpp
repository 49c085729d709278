#pragma once
// A sparse cell list: cell keys over the points' own bounding box, sorted (O(N log N) build, cells
// of size ≥ the largest cutoff), searched by binary search. For points that move without bound (the
// simulated body drifts along and towards the plate, fragments fly apart): the engine's Verlet list
// and the assembly reader's overlap check. Static points in a known box use geometry/cell_grid.hpp.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

class CellList {
 public:
  /// Bins `position` into cubic cells of edge `cell` (≥ the largest pair cutoff).
  void build(const Vec3Array& position, double cell);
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
  std::vector<std::int64_t> keys_;      // sorted cell keys, one per particle
  std::vector<std::uint32_t> order_;    // particle indices sorted by cell key
};

}  // namespace dembreak
