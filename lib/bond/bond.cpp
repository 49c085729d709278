#include "bond/bond.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "core/validate.hpp"
#include "geometry/pairs.hpp"

namespace dembreak {

void check_particles(const Vec3Array& x, const std::vector<double>& r, const std::string& origin) {
  if (x.size() != r.size())
    throw InputError(origin + ": dataset /particles/radius: must have one value per row of /particles/position (" +
                     std::to_string(x.size()) + "), got " + std::to_string(r.size()));
  require_finite({origin, "/particles/position", ""}, x);
  require_positive({origin, "/particles/radius", ""}, r);
}

Bonds make_bonds(const Vec3Array& x, const std::vector<double>& r, double eta, double lambda) {
  Bonds b;
  const auto pairs = pairs_within(x, r, eta);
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
  s.mean_coordination = mean_coordination(b.size(), particles);
  return s;
}

}  // namespace dembreak
