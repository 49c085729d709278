#pragma once
// The counting sort both cell structures bin their points with (geometry/cell_grid.hpp,
// geometry/cell_list.hpp).
#include <cstddef>
#include <vector>

namespace dembreak {

/// Points into cells by a counting sort: cell c's members are members[start[c] .. start[c + 1]),
/// in increasing point index (stable, so deterministic). cell_of[i] < cells for every point i.
template <class Cell, class Start, class Member>
void sort_into_cells(const std::vector<Cell>& cell_of, std::size_t cells, std::vector<Start>& start,
                     std::vector<Member>& members) {
  start.assign(cells + 1, 0);
  for (const Cell c : cell_of) ++start[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  members.resize(cell_of.size());
  std::vector<Start> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < cell_of.size(); ++i)
    members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<Member>(i);
}

}  // namespace dembreak
