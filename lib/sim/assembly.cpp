#include "sim/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/validate.hpp"
#include "io/hdf5.hpp"
#include "geometry/cell_list.hpp"

namespace dembreak {
Assembly read_assembly(const std::string& path, const Scene& scene, double max_overlap_fraction) {
  const H5Reader in(path);
  in.require_kind("an assembly.h5 from bond (or a packing.h5 from pack)", {"bond", "pack"});
  Assembly a;
  a.seed = in.attr_int("seed");
  a.position = in.read_vec3("/particles/position");
  const auto n = static_cast<std::int64_t>(a.position.size());
  if (n == 0) throw InputError(path + ": dataset /particles/position: holds no particles");
  require_finite({path, "/particles/position", ""}, a.position);
  a.radius = in.read_f64("/particles/radius", n);
  require_positive({path, "/particles/radius", ""}, a.radius);

  a.velocity.assign(a.size(), Vec3::Zero());
  a.angular_velocity.assign(a.size(), Vec3::Zero());
  if (in.has("/particles/velocity")) {
    a.velocity = in.read_vec3("/particles/velocity", n);
    require_finite({path, "/particles/velocity", ""}, a.velocity);
    a.has_velocities = true;
  }
  if (in.has("/particles/angular_velocity")) {
    a.angular_velocity = in.read_vec3("/particles/angular_velocity", n);
    require_finite({path, "/particles/angular_velocity", ""}, a.angular_velocity);
    a.has_velocities = true;
  }

  if (in.has("/bonds/particles")) {
    a.bond_pairs = in.read_int("/bonds/particles", -1, 2);
    const std::size_t m = a.bond_pairs.size() / 2;
    const DatasetRef pairs{path, "/bonds/particles", "bond"};
    require_pairs(pairs, a.bond_pairs, n, "particle");
    std::set<std::pair<std::int64_t, std::int64_t>> seen;
    for (std::size_t b = 0; b < m; ++b) {
      const std::int64_t i = a.bond_pairs[2 * b], j = a.bond_pairs[2 * b + 1];
      if (!seen.insert({std::min(i, j), std::max(i, j)}).second)
        invalid_value(pairs, b, "a pair no other bond joins", "(" + std::to_string(i) + ", " + std::to_string(j) + ")");
    }
    const auto mm = static_cast<std::int64_t>(m);
    if (in.has("/bonds/radius")) {
      a.bond_radius = in.read_f64("/bonds/radius", mm);
    } else {
      for (std::size_t b = 0; b < m; ++b)
        a.bond_radius.push_back(scene.bond.radius_multiplier *
                                std::min(a.radius[static_cast<std::size_t>(a.bond_pairs[2 * b])],
                                         a.radius[static_cast<std::size_t>(a.bond_pairs[2 * b + 1])]));
    }
    if (in.has("/bonds/length")) {
      a.bond_length = in.read_f64("/bonds/length", mm);
    } else {
      for (std::size_t b = 0; b < m; ++b)
        a.bond_length.push_back((a.position[static_cast<std::size_t>(a.bond_pairs[2 * b + 1])] -
                                 a.position[static_cast<std::size_t>(a.bond_pairs[2 * b])])
                                    .norm());
    }
    require_positive({path, "/bonds/radius", ""}, a.bond_radius);
    require_positive({path, "/bonds/length", ""}, a.bond_length);
  }

  // Overlaps: bonded and unbonded pairs alike (docs/physics.md: pack keeps them below 1 % of r_min).
  const double r_min = *std::min_element(a.radius.begin(), a.radius.end());
  const double r_max = *std::max_element(a.radius.begin(), a.radius.end());
  // The cell grid of the overlap check (and of the run) numbers cells by 64-bit keys: a body
  // spanning more than 10^5 diameters per axis is not one body, and would overflow them.
  Vec3 lo = a.position[0], hi = a.position[0];
  for (const auto& x : a.position) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double span = (hi - lo).maxCoeff();
  if (span > 1e5 * 2 * r_max)
    throw InputError(path + ": dataset /particles/position: the spheres span " + num(span) + " m, more than 10^5 " +
                     "diameters (" + num(2 * r_max) + " m): not one body");
  CellList cells;
  cells.build(a.position, 2 * r_max);
  cells.for_each_candidate(a.position, [&](std::uint32_t i, std::uint32_t j) {
    const double overlap = a.radius[i] + a.radius[j] - (a.position[j] - a.position[i]).norm();
    if (overlap > max_overlap_fraction * r_min)
      throw InputError(path + ": dataset /particles/position: spheres " + std::to_string(i) + " and " +
                       std::to_string(j) + " overlap by " + num(overlap) + " m = " + num(overlap / r_min) +
                       " r_min (at most " + num(max_overlap_fraction) + " r_min allowed)");
  });
  return a;
}

}  // namespace dembreak
