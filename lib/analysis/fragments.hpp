#pragma once
// Fragments = connected components of the graph of particles joined by intact bonds, found by
// breadth-first search as in the paper (§4.2.2, Fig. 14), with Boost.Graph (docs/physics.md, "Analysis").
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

struct Fragments {
  std::vector<std::int64_t> fragment;        // per particle: its fragment id, 0 = the heaviest
  std::vector<double> mass;                  // per fragment, decreasing
  std::vector<std::int64_t> particle_count;  // per fragment
  Vec3Array centroid;                        // per fragment: centre of mass of its particles

  std::size_t count() const { return mass.size(); }
  std::size_t singletons() const;
};

/// Component of every particle of the intact-bond graph (n particles; `pairs` the M×2 bond
/// indices flattened row-major, each in [0, n); `intact` M flags, non-zero = intact). Components
/// are numbered in order of their lowest particle index. Linear in n + M.
std::vector<std::int64_t> intact_components(std::size_t n, std::span<const std::int64_t> pairs,
                                            std::span<const std::uint8_t> intact);

/// Fragments numbered by decreasing mass, ties by lowest particle index (docs/file-formats.md, docs/physics.md).
Fragments label_fragments(const Vec3Array& position, std::span<const double> mass,
                          std::span<const std::int64_t> pairs, std::span<const std::uint8_t> intact);

/// The particle indices of each fragment (ascending), from per-particle ids in [0, count).
std::vector<std::vector<std::int64_t>> fragment_members(std::span<const std::int64_t> fragment,
                                                        std::size_t count);

}  // namespace dembreak
