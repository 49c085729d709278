// pack + bond: on a real packing the cell-list bond search finds exactly the brute-force bond set,
// and the coordination the pack summary reports is 2M/N of that set.
#include <gtest/gtest.h>

#include <set>

#include "bond/bond.hpp"
#include "pack/pack.hpp"

using namespace dembreak;

TEST(PackBonds, PackingBondSetEqualsBruteForce) {
  AssemblyParams a;
  a.shape = "sphere";
  a.radius = 0.012;
  a.radius_distribution = "uniform";
  a.particle_radius_min = 1.15e-3;
  a.particle_radius_max = 1.71e-3;
  a.solid_fraction = 0.57;
  const Packing p = pack_spheres(a, 4);
  ASSERT_GT(p.radius.size(), 200u);
  const Bonds b = make_bonds(p.position, p.radius, 1.1, 0.5);
  std::set<std::pair<std::int64_t, std::int64_t>> brute, got;
  for (std::size_t i = 0; i < p.radius.size(); ++i)
    for (std::size_t j = i + 1; j < p.radius.size(); ++j)
      if ((p.position[i] - p.position[j]).norm() <= 1.1 * (p.radius[i] + p.radius[j]))
        brute.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
  for (std::size_t k = 0; k < b.size(); ++k) got.insert({b.particles[2 * k], b.particles[2 * k + 1]});
  EXPECT_EQ(got.size(), b.size());  // no duplicates
  EXPECT_EQ(got, brute);
  const BondStats s = bond_stats(b, p.radius.size());
  EXPECT_DOUBLE_EQ(s.mean_coordination, 2.0 * static_cast<double>(brute.size()) / static_cast<double>(p.radius.size()));
}
