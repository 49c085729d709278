// The geometry component's spatial search against brute force over all pairs (O(N²), exact): the
// dense cell grid (pack, bond), the sparse cell list (the engine) and the pairs in contact range.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "core/rng.hpp"
#include "geometry/cell_grid.hpp"
#include "geometry/cell_list.hpp"
#include "geometry/pairs.hpp"

using namespace dembreak;

namespace {
using PairSet = std::set<std::pair<std::size_t, std::size_t>>;

/// Points uniform in a box [0, w]³ shifted by `offset` (the cell list must not care where they are).
Vec3Array cloud(std::size_t n, double w, const Vec3& offset, std::uint64_t seed) {
  Rng rng(seed);
  Vec3Array x(n);
  for (auto& p : x) p = offset + Vec3(rng.uniform(0, w), rng.uniform(0, w), rng.uniform(0, w));
  return x;
}

PairSet brute_within(const Vec3Array& x, double cutoff) {
  PairSet out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() <= cutoff) out.insert({i, j});
  return out;
}
}  // namespace

TEST(CellList, CandidatesHoldEveryPairWithinTheCellSizeWhereverThePointsAre) {
  const double cell = 0.1;
  for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(-37.3, 5e3, -2e-3), Vec3(1e6, -1e6, 3.5)}) {
    const Vec3Array x = cloud(600, 1.0, offset, 7);
    CellList cells;
    cells.build(x, cell);
    PairSet candidates;
    std::vector<std::uint32_t> near;
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      near.clear();
      cells.candidates_above(x, i, near);
      for (auto j : near) {
        EXPECT_GT(j, i);
        EXPECT_TRUE(candidates.insert({i, j}).second) << "pair listed twice: " << i << " " << j;
      }
    }
    const PairSet within = brute_within(x, cell);
    ASSERT_GT(within.size(), 100u);
    for (const auto& p : within) EXPECT_TRUE(candidates.count(p)) << p.first << " " << p.second;
    // for_each_candidate visits the same pairs, in increasing (i, j) order.
    std::vector<std::pair<std::size_t, std::size_t>> visited;
    cells.for_each_candidate(x, [&](std::uint32_t i, std::uint32_t j) { visited.emplace_back(i, j); });
    EXPECT_TRUE(std::is_sorted(visited.begin(), visited.end()));
    EXPECT_EQ(PairSet(visited.begin(), visited.end()), candidates);
  }
}

TEST(CellList, CellTableAndBinarySearchGiveTheSameCandidatesInTheSameOrder) {
  // A compact cloud gets the cell table; the same cloud forced to the binary search
  // (dense_limit 0), and a cloud with two far-flung points (a box of ~1e12 cells), use the search.
  Vec3Array spread = cloud(600, 1.0, Vec3::Zero(), 11);
  spread.push_back(Vec3(1e3, -2e3, 5e2));
  spread.push_back(Vec3(1e3 + 0.05, -2e3, 5e2));  // a pair out there, within the cell size
  for (const Vec3Array& x : {cloud(600, 1.0, Vec3(-37.3, 5e3, -2e-3), 7), spread}) {
    CellList table, search;
    table.build(x, 0.1);
    search.build(x, 0.1, 0);
    EXPECT_EQ(table.dense(), x.size() == 600) << "the far-flung cloud must not get a table";
    EXPECT_FALSE(search.dense());
    std::vector<std::uint32_t> a, b;
    std::size_t pairs = 0;
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      a.clear();
      b.clear();
      table.candidates_above(x, i, a);
      search.candidates_above(x, i, b);
      EXPECT_EQ(a, b) << "particle " << i;
      pairs += a.size();
    }
    EXPECT_GT(pairs, 1000u);
    if (x.size() == 602) {  // the outlying pair is found
      std::vector<std::uint32_t> near;
      table.candidates_above(x, 600, near);
      EXPECT_EQ(near, std::vector<std::uint32_t>{601});
    }
  }
}

TEST(CellList, ALatticeOnTheCellEdgesKeepsItsMarginCells) {
  // Points on multiples of (nearly) the cell size, where (x − origin)/cell rounds either way:
  // every pair within the cell size is still a candidate (the lowest points must not fall into
  // the margin). The cell is 1e-6 larger than the spacing: with exactly equal ones two points
  // a cell apart can round into cells two apart, which no cell list avoids.
  for (const double offset : {0.0, -0.3, 7.7, 1e3}) {
    Vec3Array x;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) x.push_back(Vec3(0.1 * i + offset, 0.1 * j - offset, 0.1 * k + 2 * offset));
    CellList cells;
    cells.build(x, 0.1 * (1 + 1e-6));
    ASSERT_TRUE(cells.dense());
    PairSet candidates;
    std::vector<std::uint32_t> near;
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      near.clear();
      cells.candidates_above(x, i, near);
      for (auto j : near) candidates.insert({i, j});
    }
    const PairSet within = brute_within(x, 0.1 * (1 + 1e-9));
    ASSERT_GE(within.size(), 3u * 6 * 6 * 5);  // at least the lattice's edges
    for (const auto& p : within) EXPECT_TRUE(candidates.count(p)) << offset << ": " << p.first << " " << p.second;
  }
}

TEST(CellGrid, PairsWithinAReachAreExactlyTheBruteForceOnes) {
  // Points partly outside the grid's cube are clamped into its border cells: still exact.
  const Vec3Array x = cloud(800, 2.2, Vec3::Constant(-1.1), 3);
  PairSet got;
  for_each_pair_within(
      x, 1.0, 0.15, [](std::size_t, std::size_t) { return 0.15; },
      [&](std::size_t i, std::size_t j, double d) {
        EXPECT_LT(i, j);
        EXPECT_NEAR(d, (x[i] - x[j]).norm(), 0.0);
        EXPECT_TRUE(got.insert({i, j}).second);
      });
  EXPECT_EQ(got, brute_within(x, 0.15));
}

TEST(Pairs, ContactRangeAndCoordinationMatchBruteForce) {
  const Vec3Array x = cloud(500, 1.0, Vec3::Constant(-0.5), 11);
  Rng rng(12);
  std::vector<double> r(x.size());
  for (auto& ri : r) ri = rng.uniform(0.02, 0.04);
  const double eta = 1.1;
  const auto pairs = pairs_within(x, r, eta);
  std::vector<std::array<std::int64_t, 2>> brute;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() <= eta * (r[i] + r[j]))
        brute.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
  ASSERT_GT(brute.size(), 50u);
  EXPECT_EQ(pairs, brute);  // the same pairs, sorted by (i, j)
  EXPECT_EQ(mean_coordination(pairs.size(), x.size()), 2.0 * static_cast<double>(brute.size()) / 500.0);
  EXPECT_EQ(mean_coordination(0, 0), 0.0);
  EXPECT_TRUE(pairs_within({Vec3::Zero()}, {1.0}, eta).empty());
}
