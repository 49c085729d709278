#pragma once
// Damage ratio (paper Eq. 17, docs/physics.md) and bond counts by failure mode.
#include <cstdint>
#include <span>
#include <vector>

namespace dembreak {

/// Per particle: D_r,i = (B0_i − B_i) / B0_i (Eq. 17) over the particle's bonds, B0_i its bonds at
/// t = 0 and B_i those still intact; NaN when B0_i = 0. `pairs`: M×2 indices flattened row-major,
/// each in [0, n) (InputError naming the bond otherwise); `intact`: M flags, non-zero = intact.
std::vector<double> particle_damage_ratio(std::size_t n, std::span<const std::int64_t> pairs,
                                          std::span<const std::uint8_t> intact);

/// The assembly's D_r = broken / initial bonds (the paper's average, §4.2.1); NaN with no bonds.
double global_damage_ratio(std::span<const std::uint8_t> intact);

/// Failure modes of /bonds/failure_mode (docs/file-formats.md).
enum class FailureMode : std::int8_t { intact = 0, tension = 1, compression = 2, shear = 3 };

struct BondCounts {
  std::int64_t initial = 0, broken = 0, tension = 0, compression = 0, shear = 0;
};

/// Counts bonds by state and failure mode. InputError naming the first bond whose mode is not in
/// 0..3 or disagrees with its intact flag (intact ⇔ mode 0).
BondCounts count_bonds(std::span<const std::uint8_t> intact, std::span<const std::int8_t> failure_mode);

}  // namespace dembreak
