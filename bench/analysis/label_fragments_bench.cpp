// Google Benchmark: fragment labelling (Boost.Graph BFS) on random graphs of N particles and
// M = 2N bonds (the paper's assembly has ~3.5–4.4 bonds per particle), half of them broken.
// Linear time means the time per bond stays flat as N grows.
#include <benchmark/benchmark.h>

#include "analysis/fragments.hpp"
#include "core/rng.hpp"

namespace {

void BM_LabelFragments(benchmark::State& state) {
  using namespace dembreak;
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::size_t m = 2 * n;
  Rng rng(1);
  std::vector<std::int64_t> pairs(2 * m);
  std::vector<std::uint8_t> intact(m);
  for (std::size_t k = 0; k < m; ++k) {
    // Local bonds (neighbours within 64 indices), as in a spatially sorted packing.
    const auto a = static_cast<std::int64_t>(rng.uniform() * static_cast<double>(n));
    const auto b = std::min<std::int64_t>(static_cast<std::int64_t>(n) - 1, a + 1 + static_cast<std::int64_t>(rng.uniform() * 64));
    pairs[2 * k] = a;
    pairs[2 * k + 1] = b;
    intact[k] = rng.uniform() < 0.5;
  }
  const Vec3Array position(n, Vec3::Zero());
  const std::vector<double> mass(n, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(label_fragments(position, mass, pairs, intact));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * m));
  state.counters["bonds"] = static_cast<double>(m);
}
BENCHMARK(BM_LabelFragments)->Arg(31250)->Arg(125000)->Arg(500000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
