// The vectorised bond loop (sim/bond_kernel.hpp) against the scalar EBPM functions it restates:
// on bonds with random geometry, loads and end velocities, one step of advance_bonds (in SIMD
// lanes on this CPU) and of advance_bond_scalar (ebpm::advance, stresses, failure, end_loads) give
// the same state, ratio and end loads bit for bit; so do bonds whose spin sends them to the scalar
// path, and broken bonds, which keep zero loads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>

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
      for (auto* o : {&c.state.oa_f0, &c.state.oa_f1, &c.state.oa_f2, &c.state.oa_m0, &c.state.oa_m1, &c.state.oa_m2,
                      &c.state.ob_m0, &c.state.ob_m1, &c.state.ob_m2})
        (*o)[k] = 0;
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i) c.x[i] += dt * c.v[i];
  return c;
}
}  // namespace

// For each tensile-stress convention of bond.tensile_stress (c = 1, −1, ½ in σ_T).
class BondKernelConvention : public ::testing::TestWithParam<double> {};

TEST_P(BondKernelConvention, LanesEqualTheScalarEbpmFunctionsBitForBit) {
  const double dt = 6e-8;
  const std::size_t n = 1000;  // several blocks, and a remainder
  Case lanes = make_case(n, 3, dt, GetParam()), scalar = make_case(n, 3, dt, GetParam());
  advance_bonds(lanes.state, 0, n, lanes.x, lanes.v, lanes.w, dt);
  int flagged = 0, broke = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!lanes.state.alive[k]) continue;
    if (!(std::abs(lanes.state.spin[k]) < kLaneSpinLimit)) {
      ++flagged;
      EXPECT_TRUE(std::isinf(lanes.state.ratio[k]));  // the marker the engine's break scan tests
      advance_bond_scalar(lanes.state, k, lanes.x, lanes.v, lanes.w, dt);
    }
    broke += lanes.state.ratio[k] >= 1;
  }
  for (std::size_t k = 0; k < n; ++k) advance_bond_scalar(scalar.state, k, scalar.x, scalar.v, scalar.w, dt);
  EXPECT_GE(flagged, static_cast<int>(n / 14));  // most fast spinners went the scalar way
  const BondState &L = lanes.state, &S = scalar.state;
  int compared = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>> fields = {
        {&L.fx0, &S.fx0}, {&L.fx1, &S.fx1}, {&L.fx2, &S.fx2}, {&L.fy0, &S.fy0}, {&L.fy1, &S.fy1},
        {&L.fy2, &S.fy2}, {&L.fa0, &S.fa0}, {&L.fa1, &S.fa1}, {&L.fa2, &S.fa2}, {&L.ma0, &S.ma0},
        {&L.ma1, &S.ma1}, {&L.ma2, &S.ma2}, {&L.mb1, &S.mb1}, {&L.mb2, &S.mb2}, {&L.ratio, &S.ratio},
        {&L.half_work, &S.half_work}, {&L.oa_f0, &S.oa_f0}, {&L.oa_f1, &S.oa_f1}, {&L.oa_f2, &S.oa_f2},
        {&L.oa_m0, &S.oa_m0}, {&L.oa_m1, &S.oa_m1}, {&L.oa_m2, &S.oa_m2}, {&L.ob_m0, &S.ob_m0},
        {&L.ob_m1, &S.ob_m1}, {&L.ob_m2, &S.ob_m2}};
    for (std::size_t f = 0; f < fields.size(); ++f) {
      ASSERT_TRUE(same((*fields[f].first)[k], (*fields[f].second)[k]))
          << "bond " << k << ", field " << f << ": " << (*fields[f].first)[k] << " vs " << (*fields[f].second)[k];
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(25 * n));
  std::cout << "bond kernel, c = " << GetParam() << ": " << flagged << " bonds on the scalar path, " << broke
            << " broke, all " << n << " bit-identical\n";
}

INSTANTIATE_TEST_SUITE_P(TensileStress, BondKernelConvention, ::testing::Values(1.0, -1.0, 0.5));
