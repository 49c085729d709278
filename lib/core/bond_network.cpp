#include "core/bond_network.hpp"

#include <limits>
#include <string>

#include "core/errors.hpp"

namespace dembreak {

std::vector<double> particle_damage_ratio(std::size_t n, std::span<const std::int64_t> pairs,
                                          std::span<const std::uint8_t> intact) {
  if (pairs.size() != 2 * intact.size())
    throw InputError("bonds: " + std::to_string(pairs.size() / 2) + " index pairs but " +
                     std::to_string(intact.size()) + " intact flags");
  std::vector<std::int64_t> initial(n, 0), remaining(n, 0);
  for (std::size_t k = 0; k < intact.size(); ++k) {
    for (int end = 0; end < 2; ++end) {
      const auto i = pairs[2 * k + static_cast<std::size_t>(end)];
      if (i < 0 || static_cast<std::size_t>(i) >= n)
        throw InputError("bond " + std::to_string(k) + ": particle index out of range [0, " + std::to_string(n) +
                         "), got " + std::to_string(i));
      initial[static_cast<std::size_t>(i)] += 1;
      if (intact[k]) remaining[static_cast<std::size_t>(i)] += 1;
    }
  }
  std::vector<double> ratio(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i)
    if (initial[i] > 0)
      ratio[i] = static_cast<double>(initial[i] - remaining[i]) / static_cast<double>(initial[i]);  // Eq. 17
  return ratio;
}

}  // namespace dembreak
