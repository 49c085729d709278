#include "analysis/damage.hpp"

#include <limits>
#include <string>

#include "core/errors.hpp"

namespace dembreak {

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
