#pragma once
// Reductions whose result does not depend on the thread count: fixed chunks summed in parallel,
// then the chunk sums added in chunk order (docs/architecture.md "Conventions": a fixed summation order).
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace dembreak {

inline constexpr std::size_t reduction_chunk = 2048;

template <class T, class F>
T deterministic_sum(std::size_t n, int threads, F&& term, T zero = T{}) {
  const std::size_t chunks = (n + reduction_chunk - 1) / reduction_chunk;
  // Up to 64 chunks (131,072 terms) on the stack: no allocation in the per-step loop.
  std::array<T, 64> small;
  std::vector<T> large;
  T* partial = small.data();
  if (chunks > small.size()) {
    large.assign(chunks, zero);
    partial = large.data();
  }
#pragma omp parallel for schedule(static) num_threads(threads) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    T s = zero;
    const std::size_t end = std::min(n, (c + 1) * reduction_chunk);
    for (std::size_t i = c * reduction_chunk; i < end; ++i) s += term(i);
    partial[c] = s;
  }
  T total = zero;
  for (std::size_t c = 0; c < chunks; ++c) total += partial[c];
  return total;
}

}  // namespace dembreak
