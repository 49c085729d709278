#include "sim/adjacency.hpp"

#include <algorithm>
#include <numeric>

namespace dembreak {

void build_adjacency(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                     std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& entries, std::size_t count) {
  count = std::min(count, first.size());
  start.assign(n + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    ++start[first[k] + 1];
    ++start[second[k] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  entries.resize(2 * count);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t k = 0; k < count; ++k) {
    entries[fill[first[k]]++] = 2 * k;
    entries[fill[second[k]]++] = 2 * k + 1;
  }
}

void append_adjacency(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                      std::size_t old_count, std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& entries) {
  const std::size_t count = first.size();
  if (old_count >= count) return;
  // The particles that get entries, ascending, each with how many (a step breaks a few bonds).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> gets;
  gets.reserve(2 * (count - old_count));
  for (std::size_t k = old_count; k < count; ++k) {
    gets.push_back({first[k], 1});
    gets.push_back({second[k], 1});
  }
  std::sort(gets.begin(), gets.end());
  std::size_t u = 0;
  for (std::size_t g = 1; g < gets.size(); ++g) {
    if (gets[g].first == gets[u].first) ++gets[u].second;
    else gets[++u] = gets[g];
  }
  gets.resize(u + 1);
  // Move the old entries right in blocks, the last first so that nothing unread is overwritten:
  // the lists of the particles after gets[k] move by the entries of gets[0..k], gets[k]'s own by
  // those of gets[0..k).
  entries.resize(2 * count);
  std::uint32_t* e = entries.data();
  std::size_t moved = 2 * (count - old_count), hi = start[n];
  for (std::size_t k = gets.size(); k-- > 0;) {
    const std::uint32_t p = gets[k].first;
    std::copy_backward(e + start[p + 1], e + hi, e + hi + moved);  // the particles after p
    hi = start[p + 1];
    moved -= gets[k].second;
    std::copy_backward(e + start[p], e + hi, e + hi + moved);  // p's own old entries
    hi = start[p];
  }
  // The new starts, and where each getting particle's new entries go: after its old ones.
  std::vector<std::uint32_t> fill(gets.size());
  std::uint32_t before = 0;  // the new entries of the particles before i
  for (std::size_t k = 0; k < gets.size(); ++k) {
    const std::uint32_t p = gets[k].first;
    const std::uint32_t next = k + 1 < gets.size() ? gets[k + 1].first : static_cast<std::uint32_t>(n);
    fill[k] = start[p + 1] + before;
    for (std::size_t i = p + 1; i <= next; ++i) start[i] += before + gets[k].second;
    before += gets[k].second;
  }
  auto slot = [&](std::uint32_t particle) -> std::uint32_t& {
    const auto it = std::lower_bound(gets.begin(), gets.end(), std::make_pair(particle, 0u));
    return fill[static_cast<std::size_t>(it - gets.begin())];
  };
  for (std::size_t k = old_count; k < count; ++k) {
    e[slot(first[k])++] = static_cast<std::uint32_t>(2 * k);
    e[slot(second[k])++] = static_cast<std::uint32_t>(2 * k + 1);
  }
}

}  // namespace dembreak
