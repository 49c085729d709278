#pragma once
// The input of `simulate`: spheres and (optionally) bonds, as `bond` writes them or as a user
// writes them by hand (docs/file-formats.md: only /particles/{position,radius} are required).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/vec.hpp"

namespace dembreak {

struct Assembly {
  Vec3Array position;
  std::vector<double> radius;
  Vec3Array velocity;          // zero when the file has none
  Vec3Array angular_velocity;  // zero when the file has none
  bool has_velocities = false;  // /particles/velocity or /particles/angular_velocity present
  std::vector<std::int64_t> bond_pairs;  // flattened M×2, i ≠ j, each pair once
  std::vector<double> bond_radius;       // r_b (file, else λ min(rA, rB))
  std::vector<double> bond_length;       // L_b (file, else the distance at t = 0)
  std::optional<std::int64_t> seed;      // root attribute `seed`: the seed `pack` used (absent by hand)
  std::size_t size() const { return radius.size(); }
  std::size_t bond_count() const { return bond_radius.size(); }
};

/// Reads and validates an assembly file: finite positions, positive radii, bond indices in
/// range and distinct, no two spheres overlapping by more than `max_overlap_fraction` × r_min.
/// Throws InputError naming the file, dataset and value (the form of core/validate.hpp).
Assembly read_assembly(const std::string& path, const Scene& scene, double max_overlap_fraction = 0.01);

}  // namespace dembreak
