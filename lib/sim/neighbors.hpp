#pragma once
// Pair search with a sorted cell list (O(N log N) build, cells of size ≥ the largest cutoff), for
// the simulation's Verlet list and the input overlap check.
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
