#pragma once
// Bond creation (docs/tools/bond.md, paper §2.1–2.3): one bond for every pair with
// |xA − xB| ≤ η (rA + rB) (η the contact radius multiplier), of radius r_b = λ·min(rA, rB) (λ the
// bond radius multiplier) and initial length |xA − xB|. The pairs come from geometry/pairs.hpp: O(N).
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/vec.hpp"

namespace dembreak {

struct Bonds {
  std::vector<std::int64_t> particles;  // M×2 row-major, i < j, sorted by (i, j)
  std::vector<double> radius;           // m
  std::vector<double> length;           // m, initial |xA − xB|
  std::size_t size() const { return radius.size(); }
};

struct BondStats {
  std::int64_t bonds = 0;
  double per_particle = 0;       // M / N
  double mean_coordination = 0;  // 2M / N
  std::int64_t isolated = 0;     // particles without a bond
};

/// Throws InputError in the form of core/validate.hpp (`<origin>: dataset <name>: …`) when
/// positions are non-finite or radii not finite and > 0, or the two have different lengths.
void check_particles(const Vec3Array& x, const std::vector<double>& r, const std::string& origin);

/// Every pair with |xA − xB| ≤ eta (rA + rB).
Bonds make_bonds(const Vec3Array& x, const std::vector<double>& r, double eta, double lambda);

BondStats bond_stats(const Bonds& b, std::size_t particles);

/// What `bond` is asked to do: read `packing`, write `output` (docs/tools/bond.md).
struct BondRequest {
  std::string packing, output, command_line;
};
/// The bond tool as a library call: reads the packing (/particles/{position,radius}, and
/// /particles/mass when present, else solid spheres of the scene's density), bonds it and writes
/// assembly.h5 atomically with provenance. Returns the statistics of the summary line.
BondStats run_bond(const Scene& scene, const BondRequest& request);

}  // namespace dembreak
