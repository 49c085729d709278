#include "bond/bond.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "bond/cell_grid.hpp"

namespace dembreak {

void check_particles(const Vec3Array& x, const std::vector<double>& r, const std::string& origin) {
  if (x.size() != r.size())
    throw InputError(origin + ": /particles/radius: must have one value per row of /particles/position (" +
                     std::to_string(x.size()) + "), got " + std::to_string(r.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(x[i][k]))
        throw InputError(origin + ": /particles/position: must be finite, got " + num(x[i][k]) + " at row " +
                         std::to_string(i));
  for (std::size_t i = 0; i < r.size(); ++i)
    if (!(std::isfinite(r[i]) && r[i] > 0))
      throw InputError(origin + ": /particles/radius: must be finite and > 0, got " + num(r[i]) + " at index " +
                       std::to_string(i));
}

Bonds make_bonds(const Vec3Array& x, const std::vector<double>& r, double eta, double lambda) {
  Bonds b;
  if (x.size() < 2) return b;
  double half = 0, r_max = 0;
  for (const auto& p : x) half = std::max(half, p.cwiseAbs().maxCoeff());
  for (double ri : r) r_max = std::max(r_max, ri);
  std::vector<std::array<std::int64_t, 2>> pairs;
  for_each_pair_within(
      x, half > 0 ? half : 1.0, 2 * eta * r_max, [&](std::size_t i, std::size_t j) { return eta * (r[i] + r[j]); },
      [&](std::size_t i, std::size_t j, double) {
        pairs.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
      });
  std::sort(pairs.begin(), pairs.end());
  b.particles.reserve(2 * pairs.size());
  b.radius.reserve(pairs.size());
  b.length.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    const auto a = static_cast<std::size_t>(i), c = static_cast<std::size_t>(j);
    b.particles.push_back(i);
    b.particles.push_back(j);
    b.radius.push_back(lambda * std::min(r[a], r[c]));
    b.length.push_back((x[a] - x[c]).norm());
  }
  return b;
}

BondStats bond_stats(const Bonds& b, std::size_t particles) {
  BondStats s;
  s.bonds = static_cast<std::int64_t>(b.size());
  if (particles == 0) return s;
  std::vector<std::uint8_t> bonded(particles, 0);
  for (auto p : b.particles) bonded[static_cast<std::size_t>(p)] = 1;
  s.isolated = static_cast<std::int64_t>(std::count(bonded.begin(), bonded.end(), 0));
  s.per_particle = static_cast<double>(s.bonds) / static_cast<double>(particles);
  s.mean_coordination = 2 * s.per_particle;
  return s;
}

}  // namespace dembreak
