#pragma once
// Damage ratio (paper Eq. 17, DESIGN §4) and bond counts by failure mode.
#include <cstdint>
#include <span>
#include <vector>

#include "core/bond_network.hpp"

namespace dembreak {

/// The assembly's D_r = broken / initial bonds (the paper's average, §4.2.1); NaN with no bonds.
double global_damage_ratio(std::span<const std::uint8_t> intact);

struct BondCounts {
  std::int64_t initial = 0, broken = 0, tension = 0, compression = 0, shear = 0;
};

/// Counts bonds by state and failure mode. InputError naming the first bond whose mode is not in
/// 0..3 or disagrees with its intact flag (intact ⇔ mode 0).
BondCounts count_bonds(std::span<const std::uint8_t> intact, std::span<const std::int8_t> failure_mode);

}  // namespace dembreak
