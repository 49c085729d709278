#pragma once
// Per-particle lists (CSR) of the pairs a particle belongs to: the gather loop sums a particle's
// bond and contact loads in the order these lists give, so they fix the summation order.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace dembreak {

/// The lists of the pairs (first[k], second[k]), k < count (all by default), in pair order:
/// entry 2k for the first particle, 2k + 1 for the second; particle i's entries are
/// entries[start[i] .. start[i + 1]).
void build_adjacency(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                     std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& entries,
                     std::size_t count = std::numeric_limits<std::size_t>::max());

/// The same lists after the pairs k ≥ old_count were appended to first/second: each particle's
/// new entries go after its old ones, which is where build_adjacency puts them (pair order), so
/// the result equals a build from scratch. The old lists move in blocks, one per particle that
/// gets entries, instead of the build's scattered writes of every entry: the few broken bonds of
/// a step become contacts this way.
void append_adjacency(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                      std::size_t old_count, std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& entries);

}  // namespace dembreak
