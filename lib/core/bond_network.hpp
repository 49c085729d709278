#pragma once
// What a bond network is made of, shared by the simulation (which breaks bonds) and the analysis
// (which counts them): the failure modes of /bonds/failure_mode and the per-particle damage ratio
// of the paper's Eq. 17 (docs/file-formats.md, docs/physics.md "Failure").
#include <cstdint>
#include <span>
#include <vector>

namespace dembreak {

/// Why a bond broke (the values of /bonds/failure_mode).
enum class FailureMode : std::int8_t { intact = 0, tension = 1, compression = 2, shear = 3 };
inline constexpr int failure_mode_count = 4;

/// Per particle: D_r,i = (B0_i − B_i) / B0_i (Eq. 17) over the particle's bonds, B0_i its bonds at
/// t = 0 and B_i those still intact; NaN when B0_i = 0. `pairs`: M×2 indices flattened row-major,
/// each in [0, n) (InputError naming the bond otherwise); `intact`: M flags, non-zero = intact.
std::vector<double> particle_damage_ratio(std::size_t n, std::span<const std::int64_t> pairs,
                                          std::span<const std::uint8_t> intact);

}  // namespace dembreak
