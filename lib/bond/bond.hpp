#pragma once
// Bond creation (DESIGN §2 `bond`, paper §2.1–2.3): one bond for every pair with
// |xA − xB| ≤ η (rA + rB) (η the contact radius multiplier), of radius r_b = λ·min(rA, rB) (λ the
// bond radius multiplier) and initial length |xA − xB|. The neighbour search is a cell list: O(N).
#include <cstdint>
#include <string>
#include <vector>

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

/// Throws InputError `<origin>: <dataset>: …` when positions are non-finite or radii not finite
/// and > 0, or the two have different lengths.
void check_particles(const Vec3Array& x, const std::vector<double>& r, const std::string& origin);

/// Every pair with |xA − xB| ≤ eta (rA + rB).
Bonds make_bonds(const Vec3Array& x, const std::vector<double>& r, double eta, double lambda);

BondStats bond_stats(const Bonds& b, std::size_t particles);

}  // namespace dembreak
