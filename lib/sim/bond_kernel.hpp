#pragma once
// The bond loop of the engine in a form the vector units can run (docs/physics.md "Bonds";
// bench/README.md "The bond kernel"): the bond state as a structure of arrays, one bond per SIMD
// lane, no branch in the loop body. Every lane does exactly the floating-point operations of the
// scalar EBPM functions (ebpm::advance, stresses, failure, end_loads, in their order), so the
// results are bitwise those of the scalar code on any instruction set; the build turns off FMA
// contraction (-ffp-contract=off) so that a wider ISA cannot change a rounding.
//
// Two things stay scalar, and bitwise equal to the lanes: a bond whose spin over the step is
// ≥ 1e-2 rad (cos and sin instead of their series: never in an impact, but in the extreme tests)
// is flagged and redone by the scalar reference path; and the breaks are booked serially in bond
// order by the engine.
//
// The end loads never go to memory per bond: each block adds them to per-particle sums
// (BondLoadSums) right after computing them, in bond order, which is the order the engine's
// gather has always summed a particle's bonds in; so the sums are bitwise those of a gather.
#include <cstdint>
#include <array>
#include <cassert>
#include <vector>

#include "core/vec.hpp"
#include "physics/ebpm.hpp"
#include "sim/model.hpp"

namespace dembreak {

/// |spin| of the step (rad, the half spin the frame carry uses) from which a bond is left to the
/// scalar path: the lanes use the series of cos and sin, exact to rounding below it.
inline constexpr double kLaneSpinLimit = 1e-2;

/// From this many bonds on, advance_bonds prefetches the bond state and the β particles in software
/// (bond_kernel.cpp, Prefetch): where the state (232 B per bond in the tiles) and the particles
/// outgrow the caches.
inline constexpr std::size_t kPrefetchFromBonds = 20000;

/// Bonds per tile of the bond state (an array of structures of arrays): a tile holds the
/// kernel's columns of kBondTile consecutive bonds, one 64-byte line per column, the lines of a
/// tile contiguous and the tiles in bond order. The kernel then walks the state as one stream of
/// memory, front to back, instead of ~30 streams (one per column), which the hardware prefetchers
/// do not keep up with and whose entries of one bond share a cache set when the columns are
/// page-aligned. bench/README.md, session 11: the bond kernel at 10^6 bonds 43.1–43.7 → 37.5–37.9
/// ms per step, at 3·10^4 573–587 → 536–544 µs; one line per column is what keeps the stream
/// cheap (tiles of 16 bonds were slower at every size).
inline constexpr std::size_t kBondTile = 8;

/// One per-bond column of doubles in BondState's tiles. Entry k is at tile k / kBondTile, the
/// column's line in it, lane k % kBondTile.
class BondColumn {
 public:
  BondColumn() = default;
  // A column is a view into its BondState's tiles: copying one would share them, so it cannot be
  // copied (BondState's copies bind their own columns).
  BondColumn(const BondColumn&) = delete;
  BondColumn& operator=(const BondColumn&) = delete;
  double& operator[](std::size_t k) {
    assert(k < size_);  // Debug builds: the last tile's padding is allocated, so ASan cannot see past k
    return base_[(k / kBondTile) * kStride + k % kBondTile];
  }
  const double& operator[](std::size_t k) const {
    assert(k < size_);
    return base_[(k / kBondTile) * kStride + k % kBondTile];
  }
  std::size_t size() const { return size_; }
  /// The column by bond, as one array (for files).
  std::vector<double> values() const;
  /// Sets every entry from v (v.size() == size()).
  void assign(const std::vector<double>& v);

  /// Doubles from one tile to the next.
  static constexpr std::size_t kStride = 29 * kBondTile;

 private:
  friend struct BondState;
  double* base_ = nullptr;
  std::size_t size_ = 0;
};

/// The bond state of a run in bond order: the kernel's doubles in tiles (kBondTile), the rest as
/// arrays.
struct BondState {
  BondState() = default;
  BondState(const BondState& o);
  BondState(BondState&& o) noexcept;
  BondState& operator=(const BondState& o);
  BondState& operator=(BondState&& o) noexcept;
  /// m bonds: every column zero, the arrays sized.
  void resize(std::size_t m);
  std::size_t size() const { return a.size(); }
  std::vector<std::uint32_t> a, b;  // ends α, β
  // The tiles' columns, in the order they lie in a tile (Column): first those the kernel writes,
  // then those it only reads.
  BondColumn fx0, fx1, fx2, fy0, fy1, fy2;  // frame x̂ and ŷ
  // The end loads F = K u in local components. F_β (force) = −F_α and M_βx = −M_αx exactly, so
  // only these eight are stored.
  BondColumn fa0, fa1, fa2, ma0, ma1, ma2, mb1, mb2;
  BondColumn ratio;      // stress / strength, the largest of Eqs 9–13
  BondColumn half_work;  // Σ F·Δu of the step (for the energy of a breaking bond)
  BondColumn spin;       // the step's half spin about the axis: ≥ kLaneSpinLimit → scalar path
  // Constants of Eq. 6 and the sections (ebpm::Stiffness: 1/A, r/I), and the K entries of the
  // bending blocks: kb_a = 12 s, kb_b = 6 s L, kb_c = (4 + φ) s L², kb_d = (2 − φ) s L².
  BondColumn inv_area, radius_over_inertia, axial, torsional, kb_a, kb_b, kb_c, kb_d;
  BondColumn inv_tensile, inv_compressive, inv_shear;  // 1 / S_T, 1 / S_C, 1 / S_S, for the lanes
  BondColumn alive;  // /bonds/intact as 1 or 0, as the lanes read it (an integer flag mixed with
                     // the lanes' double masks stops the compiler from vectorising)
  std::vector<double> s_tensile, s_compressive, s_shear;  // S_T, S_C, S_S (the scalar path's)
  double tension_bending = 1.0;  // c of σ_T = F_βx/A + c r_b|M⊥|/I (ebpm::stresses)
  std::vector<std::uint8_t> intact;   // /bonds/intact
  /// Marks bond k broken.
  void set_broken(std::size_t k) {
    intact[k] = 0;
    alive[k] = 0;
  }
  std::vector<ebpm::Stiffness> stiffness;  // as a struct, for the cold paths (energy, tests)

  /// The local loads of bond k as ebpm's 12 components.
  ebpm::Dof12 load(std::size_t k) const;
  void set_load(std::size_t k, const ebpm::Dof12& F);
  void set_frame(std::size_t k, const ebpm::Frame& f);
  ebpm::Frame frame(std::size_t k) const { return {Vec3(fx0[k], fx1[k], fx2[k]), Vec3(fy0[k], fy1[k], fy2[k])}; }
  ebpm::Strengths strength(std::size_t k) const { return {s_tensile[k], s_compressive[k], s_shear[k]}; }

  /// The columns' lines in a tile (the kernel addresses a tile's columns by these).
  enum Column : std::size_t {
    kFx0, kFx1, kFx2, kFy0, kFy1, kFy2, kFa0, kFa1, kFa2, kMa0, kMa1, kMa2, kMb1, kMb2, kRatio, kHalfWork, kSpin,
    kInvArea, kRadiusOverInertia, kAxial, kTorsional, kKbA, kKbB, kKbC, kKbD, kInvTensile, kInvCompressive,
    kInvShear, kAlive, kColumns
  };
  static_assert(kColumns * kBondTile == BondColumn::kStride);
  /// Every tiled column, in tile order.
  std::array<BondColumn*, kColumns> columns();
  /// The tile holding bond k: column c of its bonds from tile(k) + c·kBondTile.
  double* tile(std::size_t k) { return base_ + (k / kBondTile) * BondColumn::kStride; }
  const double* tile(std::size_t k) const { return base_ + (k / kBondTile) * BondColumn::kStride; }
  /// Bond k's lane in its tile: column c of bonds k … (the tile's last) from lane(k) + c·kBondTile.
  double* lane(std::size_t k) { return tile(k) + k % kBondTile; }
  /// One past the last tile's doubles.
  const double* tiles_end() const { return base_ + tiles_ * BondColumn::kStride; }

 private:
  void bind();
  std::vector<double> store_;  // the tiles, from the first 64-byte boundary in it (base_)
  double* base_ = nullptr;
  std::size_t tiles_ = 0;
};

BondState make_bond_state(const BondSet& bonds);

/// Reorders every per-bond array of s: new slot k holds what slot order[k] held (order a
/// permutation of 0..size−1). The engine uses it to move broken bonds out of the kernel's range.
void permute_bonds(BondState& s, const std::vector<std::uint32_t>& order);

/// The global end loads of bond k now (ebpm::end_loads of its frame and F; zero for a broken
/// bond), with the lanes' operations.
ebpm::EndLoads bond_end_loads(const BondState& s, std::size_t k);

/// One particle end's load that a range of bonds could not add to the sums itself (the particle's
/// first bond lies in an earlier range, which adds to it at the same time): added by the caller
/// after all ranges, in range order. The sign of the end is applied (β gets −f).
struct DeferredLoad {
  std::uint32_t particle;
  double f[3], t[3];
};

/// What advance_bonds writes besides the bond state, for the bonds [begin, end) of one range.
struct BondLoadSums {
  double* force = nullptr;   // per particle, 3 components: Σ of its bonds' end forces, bond order
  double* torque = nullptr;  // the same for the moments
  /// Per bond: bit 0 set when α's end is added to force/torque here, bit 1 for β's; an end
  /// without its bit goes to `deferred`. All set (0b11) when one range holds every bond.
  const std::uint8_t* direct = nullptr;
  std::vector<DeferredLoad>* deferred = nullptr;  // appended, in bond order
  /// Appended, in bond order: the live bonds whose ratio is ≥ 1 after the step (breaking, or
  /// left to the scalar path with ratio +inf), which the engine's break scan books.
  std::vector<std::uint32_t>* candidates = nullptr;
};

/// Advances bonds [begin, end) over one step of length dt (Eqs 4–13): increments from the
/// half-step velocities, the frame carried, F += K Δu, the failure check on F(t+Δt), and the global
/// end loads, added to `out`'s sums (a breaking bond's are zero and not added). A bond advanced
/// here has its new state and ratio; a bond whose |spin| is ≥ kLaneSpinLimit is left as it was
/// for advance_bond_scalar, with ratio +inf and nothing added (the caller adds its loads after the
/// scalar step). Whether a bond broke is ratio ≥ 1 (the caller books it, with ebpm::failure for
/// the mode). Runs on the widest vector unit the CPU has.
void advance_bonds(BondState& s, std::size_t begin, std::size_t end, const Vec3Array& x, const Vec3Array& v,
                   const Vec3Array& w, double dt, const BondLoadSums& out);

/// The same for one bond with the scalar EBPM functions: the reference the lanes equal bit for
/// bit, and the path for a bond whose spin is too large for the lanes. Returns its end loads
/// (ebpm::end_loads; zero if it broke or was broken).
ebpm::EndLoads advance_bond_scalar(BondState& s, std::size_t k, const Vec3Array& x, const Vec3Array& v,
                                   const Vec3Array& w, double dt);

}  // namespace dembreak
