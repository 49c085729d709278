// bond: the bond set against a brute-force O(N²) search, the bond radius and
// length against their definitions, and the statistics on hand-built cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "bond/bond.hpp"
#include "core/errors.hpp"
#include "core/rng.hpp"

using namespace dembreak;

namespace {
std::set<std::array<std::int64_t, 2>> brute_force(const Vec3Array& x, const std::vector<double>& r, double eta) {
  std::set<std::array<std::int64_t, 2>> s;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() <= eta * (r[i] + r[j]))
        s.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
  return s;
}

void expect_same_as_brute_force(const Vec3Array& x, const std::vector<double>& r, double eta, double lambda) {
  const Bonds b = make_bonds(x, r, eta, lambda);
  ASSERT_EQ(b.particles.size(), 2 * b.size());
  ASSERT_EQ(b.length.size(), b.size());
  std::set<std::array<std::int64_t, 2>> got;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::int64_t i = b.particles[2 * k], j = b.particles[2 * k + 1];
    EXPECT_LT(i, j);  // no self bonds, one orientation
    if (k > 0) {      // sorted by (i, j), hence no duplicates
      const std::array<std::int64_t, 2> prev{b.particles[2 * k - 2], b.particles[2 * k - 1]};
      EXPECT_LT(prev, (std::array<std::int64_t, 2>{i, j}));
    }
    got.insert({i, j});
    const auto a = static_cast<std::size_t>(i), c = static_cast<std::size_t>(j);
    EXPECT_EQ(b.radius[k], lambda * std::min(r[a], r[c]));
    EXPECT_EQ(b.length[k], (x[a] - x[c]).norm());
  }
  EXPECT_EQ(got.size(), b.size());
  EXPECT_EQ(got, brute_force(x, r, eta));
}
}  // namespace

TEST(BondSet, JitteredLatticeEqualsBruteForce) {
  // A dense body like a packing: the first 600 sites of 7×7×7 FCC cells, spacing
  // so that touching is near the bond threshold, sites jittered and radii uniform.
  Rng rng(5);
  Vec3Array x;
  std::vector<double> r;
  const double a = 2 * std::sqrt(2.0) * 1.43e-3;  // FCC cube side for touching mean spheres
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int i = 0; i < 7 && x.size() < 600; ++i)
    for (int j = 0; j < 7 && x.size() < 600; ++j)
      for (int k = 0; k < 7 && x.size() < 600; ++k)
        for (const auto& b : basis) {
          x.push_back(a * (Vec3(i, j, k) + b) + 2e-4 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
          r.push_back(rng.uniform(1.15e-3, 1.71e-3));
        }
  for (double eta : {1.0, 1.1, 1.5}) expect_same_as_brute_force(x, r, eta, 0.5);
}

TEST(BondSet, RandomCloudEqualsBruteForce) {
  // Random points in a box far from the origin, radii spanning a factor 10: exercises the
  // clamped border cells and pairs at every distance.
  Rng rng(11);
  Vec3Array x(400);
  std::vector<double> r(400);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(5 + rng.uniform(0, 0.3), rng.uniform(-0.1, 0.1), rng.uniform(0, 0.02));
    r[i] = rng.uniform(0.001, 0.01);
  }
  expect_same_as_brute_force(x, r, 1.1, 0.3);
}

TEST(BondSet, ThresholdIsInclusive) {
  // rA + rB = 2, η = 1.5: reach exactly 3 (representable), so the rule |xA − xB| ≤ η(rA + rB)
  // bonds at 3 and not at the next double above.
  const std::vector<double> r{1, 1};
  EXPECT_EQ(make_bonds({Vec3(0, 0, 0), Vec3(3, 0, 0)}, r, 1.5, 0.5).size(), 1u);
  EXPECT_EQ(make_bonds({Vec3(0, 0, 0), Vec3(std::nextafter(3.0, 4.0), 0, 0)}, r, 1.5, 0.5).size(), 0u);
  EXPECT_EQ(make_bonds({Vec3(0, 0, 0)}, {1}, 1.5, 0.5).size(), 0u);
}

TEST(BondStats, ChainAndALoneSphere) {
  // Three touching spheres in a row and one far away: 2 bonds, 1 isolated, M/N = 0.5, 2M/N = 1.
  const Vec3Array x{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0), Vec3(20, 0, 0)};
  const Bonds b = make_bonds(x, {1, 1, 1, 1}, 1.1, 0.5);
  const BondStats s = bond_stats(b, x.size());
  EXPECT_EQ(s.bonds, 2);
  EXPECT_EQ(s.isolated, 1);
  EXPECT_DOUBLE_EQ(s.per_particle, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_coordination, 1.0);
  EXPECT_EQ(b.particles, (std::vector<std::int64_t>{0, 1, 1, 2}));
  EXPECT_EQ(b.radius, (std::vector<double>{0.5, 0.5}));
}

TEST(BondInput, BadParticlesNameDatasetAndValue) {
  auto message = [](const Vec3Array& x, const std::vector<double>& r) {
    try {
      check_particles(x, r, "p.h5");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({Vec3(0, 0, 0)}, {-0.001}), "p.h5: dataset /particles/radius: entry 0: must be finite and > 0, got -0.001");
  EXPECT_EQ(message({Vec3(0, std::nan(""), 0)}, {0.001}), "p.h5: dataset /particles/position: row 0: must be finite, got (0, nan, 0)");
  EXPECT_EQ(message({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {0.001}).rfind("p.h5: dataset /particles/radius: must have one value", 0), 0u);
  EXPECT_EQ(message({Vec3(0, 0, 0)}, {0.001}), "no error");
}
