#pragma once
// Small scenes and assemblies built in code for the verification tests (no pack/bond needed), and
// the shipped scenes and the scene reader's messages for the scene tests.
#include <algorithm>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/rng.hpp"
#include "core/scene.hpp"
#include "sim/assembly.hpp"

namespace dembreak::test {

/// The folder of the shipped scenes, data/scenes/, with its trailing slash.
inline const std::string scenes_dir = std::string(DEMBREAK_SOURCE_DIR) + "/data/scenes/";

/// data/scenes/paper.json with `--set`-style overrides.
inline Scene paper_scene(const std::vector<std::string>& overrides = {}) {
  return load_scene(scenes_dir + "paper.json", overrides);
}

/// The message of the InputError that parse_scene throws on `j` read as "s.json"; "" when it
/// parses.
inline std::string scene_error(const nlohmann::json& j) {
  try {
    parse_scene(j, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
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

/// An n×n×n cubic lattice at spacing 2.02 r̄ (r̄ = 1.43 mm, the paper's mean radius), bonded by the
/// paper's rule |xA − xB| ≤ 1.1 (rA + rB) by brute force (independent of `bond`). jitter = 0 gives
/// equal radii r̄ on an exact lattice (mirror-symmetric in x and y); otherwise radii uniform in
/// [0.9, 1] r̄ and positions jittered by ±jitter r̄, drawn from Rng(seed).
inline Assembly lattice_cluster(int n, std::uint64_t seed, double jitter = 0.02) {
  const double rbar = 1.43e-3, spacing = 2.02 * rbar;
  Rng rng(seed);
  Vec3Array x;
  std::vector<double> r;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        Vec3 p = spacing * Vec3(i, j, k);
        if (jitter > 0) p += jitter * rbar * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        x.push_back(p);
        r.push_back(jitter > 0 ? rbar * rng.uniform(0.9, 1.0) : rbar);
      }
  std::vector<std::pair<int, int>> bonds;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[j] - x[i]).norm() <= 1.1 * (r[i] + r[j])) bonds.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return make_assembly(x, r, bonds);
}

}  // namespace dembreak::test
