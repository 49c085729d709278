// The Verlet pair list the engine builds (rebuild_pairs: a cell search per range of particles,
// joined in range order) against a brute-force list written here: every pair i < j within
// r_i + r_j + skin that no intact bond joins, in ascending (i, j), on a jittered lattice cluster
// whose bonded neighbours touch and whose next neighbours lie within the skin. With 1 and 3
// threads (every loop parallel), so that the ranges' joins are covered.
#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

#include "sim/impact.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

TEST(NeighborList, IsTheBruteForceListOfUnbondedPairsWithinReach) {
  const Scene scene = test::paper_scene();
  const Assembly a = test::lattice_cluster(6, 9);
  std::set<std::pair<std::uint32_t, std::uint32_t>> bonded;
  for (std::size_t b = 0; b < a.bond_count(); ++b) {
    const auto i = static_cast<std::uint32_t>(a.bond_pairs[2 * b]), j = static_cast<std::uint32_t>(a.bond_pairs[2 * b + 1]);
    bonded.insert({std::min(i, j), std::max(i, j)});
  }
  ASSERT_GT(bonded.size(), 100u);
  for (const int threads : {1, 3}) {
    ImpactSetup s;
    s.velocity = 20;
    s.angle_deg = 90;
    s.end_time = 1e-7;
    s.threads = threads;
    s.parallel_min = 1;
    const Engine e = impact_engine(scene, a, s);
    const Vec3Array& x = e.position();
    const std::vector<double>& r = e.radius();
    const double skin = e.neighbor_skin();
    ASSERT_GT(skin, 0);
    std::vector<std::uint32_t> want_i, want_j;
    std::size_t bonded_within = 0;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      for (std::uint32_t j = i + 1; j < x.size(); ++j) {
        const double cut = r[i] + r[j] + skin;
        if ((x[j] - x[i]).squaredNorm() > cut * cut) continue;
        if (bonded.count({i, j})) {
          ++bonded_within;
          continue;
        }
        want_i.push_back(i);
        want_j.push_back(j);
      }
    SCOPED_TRACE(std::to_string(threads) + " threads");
    EXPECT_GT(bonded_within, 100u);  // the list leaves out pairs it would otherwise hold
    EXPECT_GT(want_i.size(), 20u);  // and holds unbonded pairs (38 here)
    EXPECT_EQ(e.contact_first(), want_i);
    EXPECT_EQ(e.contact_second(), want_j);
  }
}
