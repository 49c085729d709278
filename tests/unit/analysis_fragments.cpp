// Fragments (BFS, Boost.Graph) against an independent union–find, and the damage ratio (Eq. 17).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "analysis/damage.hpp"
#include "analysis/fragments.hpp"
#include "core/errors.hpp"
#include "core/rng.hpp"

using namespace dembreak;

namespace {

/// Union–find with path halving: the reference partition.
struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

/// Labels renumbered by first appearance, so that two partitions compare equal as vectors.
std::vector<std::int64_t> canonical(const std::vector<std::int64_t>& label) {
  std::vector<std::int64_t> map(label.size() + 1, -1), out(label.size());
  std::int64_t next = 0;
  for (std::size_t i = 0; i < label.size(); ++i) {
    auto& m = map[static_cast<std::size_t>(label[i])];
    if (m < 0) m = next++;
    out[i] = m;
  }
  return out;
}

}  // namespace

TEST(AnalysisFragments, MatchesUnionFindOnThousandsOfRandomGraphs) {
  Rng rng(20220417);
  for (int trial = 0; trial < 3000; ++trial) {
    const auto n = 1 + static_cast<std::size_t>(rng.uniform() * 120);
    const auto m = static_cast<std::size_t>(rng.uniform() * 2.0 * static_cast<double>(n));
    std::vector<std::int64_t> pairs(2 * m);
    std::vector<std::uint8_t> intact(m);
    std::vector<double> mass(n);
    Vec3Array pos(n, Vec3::Zero());
    for (auto& x : pairs) x = static_cast<std::int64_t>(rng.uniform() * static_cast<double>(n));
    for (auto& f : intact) f = rng.uniform() < 0.6;
    for (auto& w : mass) w = 1.0 + std::floor(rng.uniform() * 3);  // integer masses: many ties
    UnionFind uf(n);
    for (std::size_t k = 0; k < m; ++k)
      if (intact[k]) uf.join(static_cast<std::size_t>(pairs[2 * k]), static_cast<std::size_t>(pairs[2 * k + 1]));
    std::vector<std::int64_t> ref(n);
    for (std::size_t i = 0; i < n; ++i) ref[i] = static_cast<std::int64_t>(uf.find(i));

    const auto f = label_fragments(pos, mass, pairs, intact);
    ASSERT_EQ(canonical(f.fragment), canonical(ref)) << "trial " << trial;
    // Numbering: decreasing mass, ties by the lowest particle index of the fragment.
    std::vector<std::size_t> lowest(f.count(), n);
    for (std::size_t i = 0; i < n; ++i) lowest[static_cast<std::size_t>(f.fragment[i])] = std::min(lowest[static_cast<std::size_t>(f.fragment[i])], i);
    double total = 0;
    for (std::size_t k = 0; k < f.count(); ++k) {
      total += f.mass[k];
      if (k > 0) {
        ASSERT_GE(f.mass[k - 1], f.mass[k]) << "trial " << trial;
        if (f.mass[k - 1] == f.mass[k]) {
          ASSERT_LT(lowest[k - 1], lowest[k]) << "trial " << trial;
        }
      }
    }
    ASSERT_DOUBLE_EQ(total, std::accumulate(mass.begin(), mass.end(), 0.0));
  }
}

TEST(AnalysisFragments, HandBuiltGraph) {
  // 0–1–2 chain (mass 3), 3 alone (mass 5), 4–5 (mass 2, bond 4–5 intact) and 5–6 broken, 6 alone (1).
  const Vec3Array pos{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0), Vec3(9, 9, 9), Vec3(0, 5, 0), Vec3(0, 7, 0), Vec3(0, 9, 0)};
  const std::vector<double> mass{1, 1, 1, 5, 1, 1, 1};
  const std::vector<std::int64_t> pairs{0, 1, 1, 2, 4, 5, 5, 6};
  const std::vector<std::uint8_t> intact{1, 1, 1, 0};
  const auto f = label_fragments(pos, mass, pairs, intact);
  EXPECT_EQ(f.fragment, (std::vector<std::int64_t>{1, 1, 1, 0, 2, 2, 3}));
  EXPECT_EQ(f.mass, (std::vector<double>{5, 3, 2, 1}));
  EXPECT_EQ(f.particle_count, (std::vector<std::int64_t>{1, 3, 2, 1}));
  EXPECT_EQ(f.singletons(), 2u);
  EXPECT_TRUE(f.centroid[1].isApprox(Vec3(2, 0, 0)));
  EXPECT_TRUE(f.centroid[2].isApprox(Vec3(0, 6, 0)));
  // Mass-weighted centroid.
  const auto g = label_fragments({Vec3(0, 0, 0), Vec3(4, 0, 0)}, std::vector<double>{3, 1}, std::vector<std::int64_t>{0, 1},
                                 std::vector<std::uint8_t>{1});
  EXPECT_DOUBLE_EQ(g.centroid[0].x(), 1.0);
}

TEST(AnalysisFragments, EqualMassTieGoesToLowestIndex) {
  const Vec3Array pos(4, Vec3::Zero());
  const std::vector<double> mass{1, 1, 1, 1};
  // {1, 3} and {0, 2}: equal mass; {0, 2} holds particle 0, so it is fragment 0.
  const auto f = label_fragments(pos, mass, std::vector<std::int64_t>{1, 3, 2, 0}, std::vector<std::uint8_t>{1, 1});
  EXPECT_EQ(f.fragment, (std::vector<std::int64_t>{0, 1, 0, 1}));
}

TEST(AnalysisFragments, NoBondsAllSingletonsAndEmpty) {
  const auto f = label_fragments({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, std::vector<double>{1, 3, 2}, {}, {});
  EXPECT_EQ(f.fragment, (std::vector<std::int64_t>{2, 0, 1}));
  EXPECT_EQ(f.singletons(), 3u);
  EXPECT_EQ(label_fragments({}, std::vector<double>{}, {}, {}).count(), 0u);
}

TEST(AnalysisFragments, OutOfRangeIndexIsAnInputError) {
  EXPECT_THROW(intact_components(2, std::vector<std::int64_t>{0, 2}, std::vector<std::uint8_t>{1}), InputError);
  EXPECT_THROW(intact_components(2, std::vector<std::int64_t>{-1, 1}, std::vector<std::uint8_t>{0}), InputError);
}

TEST(AnalysisDamage, PerParticleEq17) {
  // Star: 0 bonded to 1, 2, 3; bonds 0–2 and 0–3 broken. Particle 4 has no bonds.
  const std::vector<std::int64_t> pairs{0, 1, 0, 2, 0, 3, 1, 2};
  const std::vector<std::uint8_t> intact{1, 0, 0, 1};
  const auto d = particle_damage_ratio(5, pairs, intact);
  EXPECT_DOUBLE_EQ(d[0], 2.0 / 3.0);  // B0 = 3, B = 1
  EXPECT_DOUBLE_EQ(d[1], 0.0);        // B0 = 2, B = 2
  EXPECT_DOUBLE_EQ(d[2], 0.5);        // B0 = 2, B = 1
  EXPECT_DOUBLE_EQ(d[3], 1.0);
  EXPECT_TRUE(std::isnan(d[4]));
  EXPECT_DOUBLE_EQ(global_damage_ratio(intact), 0.5);
  EXPECT_TRUE(std::isnan(global_damage_ratio({})));
  EXPECT_THROW(particle_damage_ratio(3, std::vector<std::int64_t>{0, 3}, std::vector<std::uint8_t>{1}), InputError);
}

TEST(AnalysisDamage, BondCountsByMode) {
  const std::vector<std::uint8_t> intact{1, 0, 0, 0, 0, 1};
  const std::vector<std::int8_t> mode{0, 1, 3, 3, 2, 0};
  const auto c = count_bonds(intact, mode);
  EXPECT_EQ(c.initial, 6);
  EXPECT_EQ(c.broken, 4);
  EXPECT_EQ(c.tension, 1);
  EXPECT_EQ(c.compression, 1);
  EXPECT_EQ(c.shear, 2);
  EXPECT_THROW(count_bonds(std::vector<std::uint8_t>{0}, std::vector<std::int8_t>{0}), InputError);  // broken, mode 0
  EXPECT_THROW(count_bonds(std::vector<std::uint8_t>{1}, std::vector<std::int8_t>{2}), InputError);  // intact, mode 2
}
