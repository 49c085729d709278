// The fixed-order sums (sim/deterministic.hpp) against a serial reference written here: the chunks
// of reduction_chunk terms each summed in index order, then the chunk sums in chunk order. Terms
// spread over 16 orders of magnitude with both signs, so that any other order (one running sum,
// or chunk boundaries elsewhere) gives other bits; the test checks that it does, so that the
// comparison can fail.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/deterministic.hpp"

using namespace dembreak;

namespace {
std::vector<double> spread_terms(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> exponent(-8.0, 8.0), sign(-1.0, 1.0);
  std::vector<double> t(n);
  for (double& x : t) x = std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
  return t;
}

double chunked_reference(const std::vector<double>& t) {
  std::vector<double> partial;
  for (std::size_t start = 0; start < t.size(); start += reduction_chunk) {
    double s = 0;
    for (std::size_t i = start; i < std::min(t.size(), start + reduction_chunk); ++i) s += t[i];
    partial.push_back(s);
  }
  double total = 0;
  for (const double p : partial) total += p;
  return total;
}

double running_sum(const std::vector<double>& t) {
  double s = 0;
  for (const double x : t) s += x;
  return s;
}
}  // namespace

TEST(DeterministicSum, EqualsTheChunkedSerialSumForAnyThreadCount) {
  bool order_mattered = false;
  for (const std::size_t n : {0u, 1u, 2047u, 2048u, 2049u, 13279u, 140000u}) {  // 140,000: more than the 64 stack chunks
    const std::vector<double> t = spread_terms(n, static_cast<unsigned>(n) + 3);
    const double want = chunked_reference(t);
    order_mattered = order_mattered || running_sum(t) != want;
    for (const int threads : {1, 2, 3}) {
      const double got = deterministic_sum<double>(n, threads, [&](std::size_t i) { return t[i]; });
      EXPECT_EQ(got, want) << "n " << n << ", threads " << threads;
    }
  }
  EXPECT_TRUE(order_mattered) << "the terms do not tell summation orders apart";
}

TEST(DeterministicSum, TheTeamVersionGivesEveryThreadTheSameBits) {
  for (const std::size_t n : {1u, 2049u, 13279u, 140000u}) {
    const std::vector<double> t = spread_terms(n, static_cast<unsigned>(n) + 11);
    const double want = chunked_reference(t);
    for (const int threads : {1, 2, 3}) {
      std::vector<double> partial(reduction_chunks(n));
      std::vector<double> got(static_cast<std::size_t>(threads), std::nan(""));
#pragma omp parallel num_threads(threads)
      {
        const double s = team_deterministic_sum<double>(n, [&](std::size_t i) { return t[i]; }, partial.data());
        got[static_cast<std::size_t>(omp_get_thread_num())] = s;
      }
      for (std::size_t k = 0; k < got.size(); ++k)
        EXPECT_EQ(got[k], want) << "n " << n << ", threads " << threads << ", thread " << k;
    }
  }
}
