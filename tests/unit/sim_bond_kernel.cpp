// The vectorised bond loop (sim/bond_kernel.hpp) against the scalar EBPM functions it restates:
// on bonds with random geometry, loads and end velocities, one step of advance_bonds (in SIMD
// lanes on this CPU) and of advance_bond_scalar (ebpm::advance, stresses, failure, end_loads) give
// the same state, ratio and end loads bit for bit (the lanes' end loads as they add them to the
// particle sums); so do bonds whose spin sends them to the scalar path, and broken bonds, which
// keep zero loads. The deferred ends of a split into ranges add up to the same sums bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "sim/bond_kernel.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  BondState state;
  Vec3Array x, v, w;
};

/// n bonds, each between its own two spheres, with jittered geometry, a loaded history (a few
/// scalar steps) and random velocities; every 7th bond spins fast enough for the scalar path and
/// every 11th is broken.
Case make_case(std::size_t n, std::uint64_t seed, double dt, double tension_bending) {
  const Scene scene = test::paper_scene();
  Rng rng(seed);
  Vec3Array x;
  std::vector<double> r;
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 c(0.01 * static_cast<double>(k), 0, 0);
    const Vec3 axis = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const double ra = 1.43e-3 * rng.uniform(0.8, 1.2), rb = 1.43e-3 * rng.uniform(0.8, 1.2);
    x.push_back(c);
    x.push_back(c + (ra + rb) * rng.uniform(0.98, 1.08) * axis);
    r.push_back(ra);
    r.push_back(rb);
    pairs.emplace_back(static_cast<int>(2 * k), static_cast<int>(2 * k + 1));
  }
  const Assembly a = test::make_assembly(x, r, pairs);
  Case c;
  c.state = make_bond_state(make_bonds(a, scene.bond, seed, a.position));
  c.state.tension_bending = tension_bending;
  c.x = a.position;
  c.v.resize(x.size());
  c.w.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    c.v[i] = Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
    c.w[i] = Vec3(rng.uniform(-3e3, 3e3), rng.uniform(-3e3, 3e3), rng.uniform(-3e3, 3e3));
  }
  // A loaded history: a few scalar steps with the particles moving.
  for (int step = 0; step < 5; ++step) {
    for (std::size_t i = 0; i < x.size(); ++i) c.x[i] += dt * c.v[i];
    for (std::size_t k = 0; k < n; ++k) advance_bond_scalar(c.state, k, c.x, c.v, c.w, dt);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 7 == 3) c.w[2 * k + 1] = Vec3(0, 0, 2e6);  // ~0.03 rad per step about some axis
    if (k % 11 == 5) {  // broken as the engine leaves a bond: no load held or applied
      c.state.set_broken(k);
      c.state.set_load(k, ebpm::Dof12{});
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i) c.x[i] += dt * c.v[i];
  return c;
}
}  // namespace

// For each tensile-stress convention of bond.tensile_stress (c = 1, −1, ½ in σ_T).
class BondKernelConvention : public ::testing::TestWithParam<double> {};

/// The per-particle sums and bookkeeping of one call of advance_bonds over [begin, end).
struct Sums {
  Vec3Array force, torque;
  std::vector<DeferredLoad> deferred;
  std::vector<std::uint32_t> candidates;
  BondLoadSums out(const std::vector<std::uint8_t>& direct) {
    BondLoadSums o;
    o.force = force.data()->data();
    o.torque = torque.data()->data();
    o.direct = direct.data();
    o.deferred = &deferred;
    o.candidates = &candidates;
    return o;
  }
};

bool same3(const Vec3& a, const Vec3& b) { return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]); }

/// advance_bonds over n bonds of make_case against the scalar path, field by field and bit by bit.
void expect_lanes_equal_the_scalar_path(std::size_t n, double tension_bending) {
  const double dt = 6e-8;
  Case lanes = make_case(n, 3, dt, tension_bending), scalar = make_case(n, 3, dt, tension_bending);
  Sums sums{Vec3Array(2 * n, Vec3::Zero()), Vec3Array(2 * n, Vec3::Zero()), {}, {}};
  const std::vector<std::uint8_t> direct(n, 3);
  advance_bonds(lanes.state, 0, n, lanes.x, lanes.v, lanes.w, dt, sums.out(direct));
  EXPECT_TRUE(sums.deferred.empty());
  int flagged = 0, broke = 0;
  std::vector<std::uint32_t> expected_candidates;
  std::vector<bool> was_flagged(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    if (!lanes.state.alive[k]) continue;
    if (lanes.state.ratio[k] >= 1) expected_candidates.push_back(static_cast<std::uint32_t>(k));
    if (!(std::abs(lanes.state.spin[k]) < kLaneSpinLimit)) {
      ++flagged;
      was_flagged[k] = true;
      EXPECT_TRUE(std::isinf(lanes.state.ratio[k]));  // the marker the engine's break scan tests
      advance_bond_scalar(lanes.state, k, lanes.x, lanes.v, lanes.w, dt);
    }
    broke += lanes.state.ratio[k] >= 1;
  }
  EXPECT_EQ(sums.candidates, expected_candidates);
  std::vector<ebpm::EndLoads> reference;
  for (std::size_t k = 0; k < n; ++k)
    reference.push_back(advance_bond_scalar(scalar.state, k, scalar.x, scalar.v, scalar.w, dt));
  EXPECT_GE(flagged, static_cast<int>(n / 14));  // most fast spinners went the scalar way
  const BondState &L = lanes.state, &S = scalar.state;
  int compared = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<std::pair<const BondColumn*, const BondColumn*>> fields = {
        {&L.fx0, &S.fx0}, {&L.fx1, &S.fx1}, {&L.fx2, &S.fx2}, {&L.fy0, &S.fy0}, {&L.fy1, &S.fy1},
        {&L.fy2, &S.fy2}, {&L.fa0, &S.fa0}, {&L.fa1, &S.fa1}, {&L.fa2, &S.fa2}, {&L.ma0, &S.ma0},
        {&L.ma1, &S.ma1}, {&L.ma2, &S.ma2}, {&L.mb1, &S.mb1}, {&L.mb2, &S.mb2}, {&L.ratio, &S.ratio},
        {&L.half_work, &S.half_work}};
    for (std::size_t f = 0; f < fields.size(); ++f) {
      ASSERT_TRUE(same((*fields[f].first)[k], (*fields[f].second)[k]))
          << "bond " << k << ", field " << f << ": " << (*fields[f].first)[k] << " vs " << (*fields[f].second)[k];
      ++compared;
    }
    // The end loads: each bond has its own two spheres, so a sphere's sum is its one end. A bond
    // on the scalar path added nothing (the engine adds it after); bond_end_loads, which the
    // engine uses then, gives the scalar loads for every bond that still holds.
    const ebpm::EndLoads& R = reference[k];
    const Vec3 fa = was_flagged[k] ? Vec3::Zero() : R.force_a, ma = was_flagged[k] ? Vec3::Zero() : R.moment_a;
    const Vec3 fb = was_flagged[k] ? Vec3::Zero() : R.force_b, mb = was_flagged[k] ? Vec3::Zero() : R.moment_b;
    ASSERT_TRUE(same3(sums.force[2 * k], fa) && same3(sums.torque[2 * k], ma)) << "bond " << k << ", α's end loads";
    ASSERT_TRUE(same3(sums.force[2 * k + 1], fb) && same3(sums.torque[2 * k + 1], mb)) << "bond " << k << ", β's";
    if (L.alive[k] != 0.0 && L.ratio[k] < 1) {
      const ebpm::EndLoads E = bond_end_loads(L, k);
      ASSERT_TRUE(same3(E.force_a, R.force_a) && same3(E.moment_a, R.moment_a) && same3(E.force_b, R.force_b) &&
                  same3(E.moment_b, R.moment_b))
          << "bond " << k << ": bond_end_loads";
    }
    compared += 4;
  }
  EXPECT_EQ(compared, static_cast<int>(20 * n));
  std::cout << "bond kernel, c = " << tension_bending << ": " << flagged << " bonds on the scalar path, " << broke
            << " broke, all " << n << " bit-identical\n";
}

TEST_P(BondKernelConvention, LanesEqualTheScalarEbpmFunctionsBitForBit) {
  expect_lanes_equal_the_scalar_path(1003, GetParam());  // several blocks, a remainder, a partial tile
}

// A body large enough for the kernel's software prefetch (which must change nothing; its addresses
// run past the narrow columns' ends, which ASan would report if they were loads).
TEST(BondKernel, LanesWithPrefetchEqualTheScalarPathBitForBit) {
  const std::size_t n = kPrefetchFromBonds + 1000 + 37;
  expect_lanes_equal_the_scalar_path(n, 1.0);
}

INSTANTIATE_TEST_SUITE_P(TensileStress, BondKernelConvention, ::testing::Values(1.0, -1.0, 0.5));

// Bonds sharing particles (a chain i–i+1, then the bonds i–i+2, over 600 spheres: four bonds per
// sphere, so the order of a sum changes its rounding), split into three ranges as
// the engine splits them between threads: each range adds the ends whose particle's first bond
// it holds and defers the others; the deferred ones added after, range by range, give the sums of
// one range bit for bit (the bond order of every particle's sum is kept).
TEST(BondKernel, RangesWithDeferredEndsSumLikeOneRange) {
  const double dt = 6e-8;
  const Scene scene = test::paper_scene();
  Rng rng(11);
  const std::size_t np = 600;
  Vec3Array x;
  std::vector<double> r;
  for (std::size_t i = 0; i < np; ++i) {
    x.push_back(Vec3(2.6e-3 * static_cast<double>(i), rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4)));
    r.push_back(1.43e-3 * rng.uniform(0.95, 1.05));
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i + 1 < np; ++i) pairs.emplace_back(static_cast<int>(i), static_cast<int>(i + 1));
  for (std::size_t i = 0; i + 2 < np; ++i) pairs.emplace_back(static_cast<int>(i), static_cast<int>(i + 2));
  const Assembly a = test::make_assembly(x, r, pairs);
  const BondState start = make_bond_state(make_bonds(a, scene.bond, 11, a.position));
  Vec3Array v(np), w(np);
  for (std::size_t i = 0; i < np; ++i) {
    v[i] = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    w[i] = Vec3(rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3));
  }
  Vec3Array xs = a.position;
  for (std::size_t i = 0; i < np; ++i) xs[i] += dt * v[i];
  const std::size_t m = start.size();

  BondState one = start;
  Sums whole{Vec3Array(np, Vec3::Zero()), Vec3Array(np, Vec3::Zero()), {}, {}};
  const std::vector<std::uint8_t> all(m, 3);
  advance_bonds(one, 0, m, xs, v, w, dt, whole.out(all));

  const std::size_t ranges = 3;
  auto begin_of = [&](std::size_t q) { return m * q / ranges; };
  // Ranges that begin inside a tile of the bond state (the engine's begin at one): the kernel's
  // partial tiles are covered too.
  ASSERT_NE(begin_of(1) % kBondTile, 0u);
  ASSERT_NE(begin_of(2) % kBondTile, 0u);
  auto range_of = [&](std::size_t b) {
    std::size_t q = 0;
    while (q + 1 < ranges && b >= begin_of(q + 1)) ++q;
    return q;
  };
  std::vector<std::size_t> first(np, ranges);
  for (std::size_t b = 0; b < m; ++b)
    for (const std::uint32_t p : {start.a[b], start.b[b]}) first[p] = std::min(first[p], range_of(b));
  std::vector<std::uint8_t> direct(m);
  for (std::size_t b = 0; b < m; ++b)
    direct[b] = static_cast<std::uint8_t>((first[start.a[b]] == range_of(b) ? 1 : 0) | (first[start.b[b]] == range_of(b) ? 2 : 0));
  BondState split = start;
  Sums parts{Vec3Array(np, Vec3::Zero()), Vec3Array(np, Vec3::Zero()), {}, {}};
  std::vector<std::vector<DeferredLoad>> deferred(ranges);
  for (std::size_t q = ranges; q-- > 0;) {  // the order the ranges run in does not matter
    BondLoadSums o = parts.out(direct);
    o.deferred = &deferred[q];
    advance_bonds(split, begin_of(q), begin_of(q + 1), xs, v, w, dt, o);
  }
  std::size_t n_deferred = 0;
  for (std::size_t q = 1; q < ranges; ++q)
    for (const DeferredLoad& d : deferred[q]) {
      parts.force[d.particle] += Vec3(d.f[0], d.f[1], d.f[2]);
      parts.torque[d.particle] += Vec3(d.t[0], d.t[1], d.t[2]);
      ++n_deferred;
    }
  EXPECT_TRUE(deferred[0].empty());
  EXPECT_GT(n_deferred, np / 2);  // the i–i+2 bonds of the later ranges end on spheres whose first bond is earlier
  for (std::size_t i = 0; i < np; ++i)
    ASSERT_TRUE(same3(parts.force[i], whole.force[i]) && same3(parts.torque[i], whole.torque[i])) << "sphere " << i;
  // The test must see non-trivial sums: every sphere has bonds on two sides.
  EXPECT_GT(whole.force[np / 2].norm(), 0.0);
}

/// Every tiled column of BondState, listed here independently of BondState::columns().
std::vector<BondColumn BondState::*> tiled_columns() {
  return {&BondState::inv_area, &BondState::radius_over_inertia, &BondState::axial, &BondState::torsional,
          &BondState::kb_a, &BondState::kb_b, &BondState::kb_c, &BondState::kb_d, &BondState::inv_tensile,
          &BondState::inv_compressive, &BondState::inv_shear, &BondState::fx0, &BondState::fx1,
          &BondState::fx2, &BondState::fy0, &BondState::fy1, &BondState::fy2, &BondState::fa0,
          &BondState::fa1, &BondState::fa2, &BondState::ma0, &BondState::ma1, &BondState::ma2,
          &BondState::mb1, &BondState::mb2, &BondState::ratio, &BondState::half_work, &BondState::spin,
          &BondState::alive};
}

/// The strengths, the per-bond doubles that stay plain arrays.
std::vector<std::vector<double> BondState::*> strength_arrays() {
  return {&BondState::s_tensile, &BondState::s_compressive, &BondState::s_shear};
}

/// t holds what s holds, in every tiled column and array, bit for bit.
::testing::AssertionResult same_bonds(const BondState& t, const BondState& s) {
  if (t.size() != s.size()) return ::testing::AssertionFailure() << t.size() << " bonds, expected " << s.size();
  for (auto col : tiled_columns())
    for (std::size_t k = 0; k < s.size(); ++k)
      if (!same((t.*col)[k], (s.*col)[k])) return ::testing::AssertionFailure() << "bond " << k << " differs";
  if (t.a != s.a || t.b != s.b || t.intact != s.intact) return ::testing::AssertionFailure() << "ends or flags differ";
  for (auto col : strength_arrays())
    for (std::size_t k = 0; k < s.size(); ++k)
      if (!same((t.*col)[k], (s.*col)[k])) return ::testing::AssertionFailure() << "strength of bond " << k << " differs";
  for (std::size_t k = 0; k < s.size(); ++k)
    if (!same(t.stiffness[k].axial, s.stiffness[k].axial) || !same(t.stiffness[k].length, s.stiffness[k].length))
      return ::testing::AssertionFailure() << "stiffness of bond " << k << " differs";
  if (!same(t.tension_bending, s.tension_bending)) return ::testing::AssertionFailure() << "tension_bending differs";
  return ::testing::AssertionSuccess();
}

TEST(BondKernel, CopiesAndMovesOfTheStateHoldTheSameBonds) {
  // The tiles sit at the first 64-byte boundary of each state's own allocation, so a copy must copy
  // the tiles, not the allocation; its columns must point into its own tiles (a write to the copy
  // leaves the original as it was); a moved-from state must take a new state.
  const Case c = make_case(37, 5, 2e-8, 1.0);  // 37 bonds: the last tile partial
  const BondState& s = c.state;
  std::vector<BondState> copies;
  std::vector<std::vector<char>> spacers;  // allocations in between, so that the copies' offsets differ
  for (std::size_t i = 0; i < 8; ++i) {
    spacers.emplace_back(16 * i + 8);
    copies.emplace_back(s);
  }
  for (const BondState& t : copies) {
    EXPECT_TRUE(same_bonds(t, s));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(t.tile(0)) % 64, 0u);
  }
  BondState assigned;
  assigned = s;
  EXPECT_TRUE(same_bonds(assigned, s));
  assigned.fa0[36] = 1.5;  // the copy's own tiles
  EXPECT_FALSE(same(s.fa0[36], 1.5));
  const BondState& alias = assigned;
  assigned = alias;  // self-assignment keeps the state
  EXPECT_TRUE(same(assigned.fa0[36], 1.5));
  BondState moved(std::move(assigned));
  EXPECT_TRUE(same(moved.fa0[36], 1.5));
  assigned = s;  // a moved-from state takes a new one
  EXPECT_TRUE(same_bonds(assigned, s));
  BondState& self = moved;
  moved = std::move(self);  // self-move keeps the state
  EXPECT_TRUE(same(moved.fa0[36], 1.5));
}

TEST(BondKernel, PermuteBondsMovesEveryPerBondArray) {
  // Slot k after the permutation holds what slot order[k] held, in every array the kernel and the
  // engine read (listed here independently of permute_bonds' own list).
  const Case c = make_case(37, 5, 2e-8, 1.0);
  std::vector<std::uint32_t> order(c.state.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = (k * 10 + 3) % 37;  // 10 is coprime to 37
  BondState p = c.state;
  permute_bonds(p, order);
  const BondState& s = c.state;
  for (auto col : tiled_columns())
    for (std::size_t k = 0; k < order.size(); ++k) ASSERT_TRUE(same((p.*col)[k], (s.*col)[order[k]])) << k;
  for (auto col : strength_arrays())
    for (std::size_t k = 0; k < order.size(); ++k) ASSERT_TRUE(same((p.*col)[k], (s.*col)[order[k]])) << k;
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_EQ(p.a[k], s.a[order[k]]);
    EXPECT_EQ(p.b[k], s.b[order[k]]);
    EXPECT_EQ(p.intact[k], s.intact[order[k]]);
    EXPECT_TRUE(same(p.stiffness[k].length, s.stiffness[order[k]].length));
    EXPECT_TRUE(same(p.stiffness[k].axial, s.stiffness[order[k]].axial));
  }
  EXPECT_GT(std::count(s.intact.begin(), s.intact.end(), 0), 0);  // broken bonds moved too
}
