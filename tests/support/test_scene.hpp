#pragma once
// Small scenes and assemblies built in code for the verification tests (no pack/bond needed).
#include <algorithm>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "sim/assembly.hpp"

namespace dembreak::test {

/// data/scenes/paper.json with `--set`-style overrides.
inline Scene paper_scene(const std::vector<std::string>& overrides = {}) {
  return load_scene(std::string(DEMBREAK_SOURCE_DIR) + "/data/scenes/paper.json", overrides);
}

/// An assembly of the given spheres; bonds (i, j) with r_b = λ min(rA, rB) and L = |xB − xA|.
inline Assembly make_assembly(const Vec3Array& x, const std::vector<double>& r,
                              const std::vector<std::pair<int, int>>& bonds = {}, double lambda = 0.5) {
  Assembly a;
  a.position = x;
  a.radius = r;
  a.velocity.assign(x.size(), Vec3::Zero());
  a.angular_velocity.assign(x.size(), Vec3::Zero());
  for (auto [i, j] : bonds) {
    a.bond_pairs.push_back(i);
    a.bond_pairs.push_back(j);
    a.bond_radius.push_back(lambda * std::min(r[static_cast<std::size_t>(i)], r[static_cast<std::size_t>(j)]));
    a.bond_length.push_back((x[static_cast<std::size_t>(j)] - x[static_cast<std::size_t>(i)]).norm());
  }
  return a;
}

}  // namespace dembreak::test
