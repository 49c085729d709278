#include "analysis/damage.hpp"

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

double global_damage_ratio(std::span<const std::uint8_t> intact) {
  if (intact.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t broken = 0;
  for (auto f : intact) broken += f ? 0 : 1;
  return static_cast<double>(broken) / static_cast<double>(intact.size());
}

BondCounts count_bonds(std::span<const std::uint8_t> intact, std::span<const std::int8_t> failure_mode) {
  if (failure_mode.size() != intact.size())
    throw InputError("bonds: " + std::to_string(intact.size()) + " intact flags but " +
                     std::to_string(failure_mode.size()) + " failure modes");
  BondCounts c;
  c.initial = static_cast<std::int64_t>(intact.size());
  for (std::size_t k = 0; k < intact.size(); ++k) {
    const int mode = failure_mode[k];
    if (mode < 0 || mode > 3)
      throw InputError("bond " + std::to_string(k) + ": failure mode must be 0..3, got " + std::to_string(mode));
    if ((intact[k] != 0) != (mode == 0))
      throw InputError("bond " + std::to_string(k) + ": failure mode " + std::to_string(mode) +
                       " disagrees with intact flag " + std::to_string(int{intact[k]}));
    switch (static_cast<FailureMode>(mode)) {
      case FailureMode::intact: break;
      case FailureMode::tension: ++c.tension; break;
      case FailureMode::compression: ++c.compression; break;
      case FailureMode::shear: ++c.shear; break;
    }
  }
  c.broken = c.tension + c.compression + c.shear;
  return c;
}

}  // namespace dembreak
