#pragma once
// Reductions whose result does not depend on the thread count: fixed chunks summed in parallel,
// then the chunk sums added in chunk order (docs/architecture.md "Conventions": a fixed summation order).
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace dembreak {

inline constexpr std::size_t reduction_chunk = 2048;

inline std::size_t reduction_chunks(std::size_t n) { return (n + reduction_chunk - 1) / reduction_chunk; }

/// The sum of chunk c: its terms added in index order.
template <class T, class F>
T chunk_sum(std::size_t c, std::size_t n, F& term, T zero) {
  T s = zero;
  const std::size_t end = std::min(n, (c + 1) * reduction_chunk);
  for (std::size_t i = c * reduction_chunk; i < end; ++i) s += term(i);
  return s;
}

template <class T, class F>
T deterministic_sum(std::size_t n, int threads, F&& term, T zero = T{}) {
  const std::size_t chunks = reduction_chunks(n);
  // Up to 64 chunks (131,072 terms) on the stack: no allocation in the per-step loop.
  std::array<T, 64> small;
  std::vector<T> large;
  T* partial = small.data();
  if (chunks > small.size()) {
    large.assign(chunks, zero);
    partial = large.data();
  }
#pragma omp parallel for schedule(static) num_threads(threads) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) partial[c] = chunk_sum(c, n, term, zero);
  T total = zero;
  for (std::size_t c = 0; c < chunks; ++c) total += partial[c];
  return total;
}

/// The same sum for the threads of the enclosing parallel region, all of which call it: the chunk
/// sums shared out among them (an orphaned omp for, whose end is a barrier) into `partial` (one
/// entry per chunk, shared by the team: reduction_chunks(n) of them), then added in chunk order
/// by every thread. Every thread returns deterministic_sum's total, bit for bit.
template <class T, class F>
T team_deterministic_sum(std::size_t n, F&& term, T* partial, T zero = T{}) {
  const std::size_t chunks = reduction_chunks(n);
#pragma omp for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) partial[c] = chunk_sum(c, n, term, zero);
  T total = zero;
  for (std::size_t c = 0; c < chunks; ++c) total += partial[c];
  return total;
}

}  // namespace dembreak
