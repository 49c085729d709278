// append_adjacency against a build from scratch (build_adjacency's counting sort, a different
// algorithm): after pairs are appended, every particle's list must be the same, entry for entry,
// since the gather loop sums a particle's contact loads in this order.
#include <gtest/gtest.h>

#include <random>

#include "sim/adjacency.hpp"

using namespace dembreak;

namespace {
void random_pairs(std::mt19937& rng, std::size_t n, std::size_t count, std::vector<std::uint32_t>& a,
                  std::vector<std::uint32_t>& b) {
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(n - 1));
  for (std::size_t k = 0; k < count; ++k) {
    std::uint32_t i = pick(rng), j = pick(rng);
    while (j == i) j = pick(rng);
    a.push_back(std::min(i, j));
    b.push_back(std::max(i, j));
  }
}
}  // namespace

TEST(Adjacency, AppendingPairsGivesTheListsABuildFromScratchGives) {
  std::mt19937 rng(7);
  for (const std::size_t n : {1u, 2u, 5u, 40u, 1000u}) {
    std::vector<std::uint32_t> a, b, start, entries, want_start, want_entries;
    if (n > 1) random_pairs(rng, n, 3 * n, a, b);
    build_adjacency(n, a, b, start, entries);
    // Several appends of different sizes, including none and one, as steps with breaks give.
    for (const std::size_t added : {0u, 1u, 3u, 17u, 250u}) {
      const std::size_t old = a.size();
      if (n > 1) random_pairs(rng, n, added, a, b);
      append_adjacency(n, a, b, old, start, entries);
      build_adjacency(n, a, b, want_start, want_entries);
      ASSERT_EQ(start, want_start) << "n " << n << ", " << added << " appended";
      ASSERT_EQ(entries, want_entries) << "n " << n << ", " << added << " appended";
    }
  }
}

TEST(Adjacency, APairOfTheLastParticleAndTheFirst) {
  // The extremes of the shift: a new pair of particles 0 and n − 1 moves every list but the first.
  std::vector<std::uint32_t> a = {1, 2}, b = {2, 3}, start, entries;
  build_adjacency(4, a, b, start, entries);
  a.push_back(0);
  b.push_back(3);
  append_adjacency(4, a, b, 2, start, entries);
  EXPECT_EQ(start, (std::vector<std::uint32_t>{0, 1, 2, 4, 6}));
  EXPECT_EQ(entries, (std::vector<std::uint32_t>{4, 0, 1, 2, 3, 5}));
}
