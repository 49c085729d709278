// The contact loop in SIMD lanes (sim/contact_kernel.hpp) against the scalar Hertz–Mindlin law it
// restates (advance_contact_scalar: hm::normal_force, hm::tangential_step, hm::rolling_coefficient
// on Eigen vectors, the engine's loop before the lanes): on pairs with random geometry, overlaps,
// velocities and tangential histories, one call of advance_contacts (the widest instruction set of
// this CPU, its AVX2 gather and copy-back where the CPU has them) and the scalar law per pair give
// the same ξ_t, S_t, energies, dissipation, forces, torques and rolling coefficients bit for bit,
// for all four physics variants, with and without the normal force's clip, and for a split of the
// pairs into ranges that are not multiples of the gather's four or the block. The cases include
// every branch of the scalar law: apart pairs (with a history to lose), a zero tangential spring,
// Coulomb sliding, spheres that do not spin, and a negative (attracting) damped normal force.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/contact_kernel.hpp"
#include "sim/engine.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Per-pair results, one array per ContactState field.
struct Results {
  std::vector<double> xi, st_prev, power_prev, energy, dissipated, force, torque_i, torque_j, roll_i, roll_j;
  explicit Results(std::size_t n)
      : xi(3 * n), st_prev(n), power_prev(n), energy(n), dissipated(n), force(3 * n), torque_i(3 * n),
        torque_j(3 * n), roll_i(n), roll_j(n) {}
  ContactState state() {
    return {xi.data(),       st_prev.data(),  power_prev.data(), energy.data(), dissipated.data(),
            force.data(),    torque_i.data(), torque_j.data(),   roll_i.data(), roll_j.data()};
  }
};

/// n pairs over 2n + 2 spheres in scattered order as a neighbour list has them (a sphere placed
/// before may be the i of later pairs), with the paper's particle–particle constants.
struct Case {
  std::vector<double> x, v, w, v_pred, w_pred, radius, mass, inertia;
  std::vector<std::uint32_t> i, j;
  Results history;  // the state before the step
  hm::Pair pair;

  Case(std::size_t n, std::uint64_t seed, bool clip) : history(n) {
    const Scene scene = test::paper_scene();
    pair = engine_config(scene, RunOptions{}).particle_contact;
    pair.clip_normal_force = clip;
    Rng rng(seed);
    const std::size_t spheres = 2 * n + 2;  // at most 2 placed per pair: an unplaced b is always left
    const double density = scene.particle.density;
    auto random3 = [&](std::vector<double>& a, double scale) {
      for (int c = 0; c < 3; ++c) a.push_back(rng.uniform(-scale, scale));
    };
    for (std::size_t s = 0; s < spheres; ++s) {
      const double r = 1.43e-3 * rng.uniform(0.8, 1.2);
      radius.push_back(r);
      mass.push_back(density * 4.0 / 3.0 * 3.14159265358979 * r * r * r);
      inertia.push_back(0.4 * mass.back() * r * r);
      random3(v, 5.0);
      random3(w, 3e3);
      random3(v_pred, 5.0);
      random3(w_pred, 3e3);
      if (s % 9 == 4) {  // a sphere that does not spin: rolling friction's ω = 0 branch
        for (int c = 0; c < 3; ++c) w_pred[3 * s + c] = 0.0;
      }
      x.insert(x.end(), {0.0, 0.0, 0.0});
    }
    // Pair k: sphere a placed by its partner b at a random direction and gap; a sphere is placed
    // once, as the b of its first pair.
    std::vector<bool> placed(spheres, false);
    for (std::size_t k = 0; k < n; ++k) {
      auto a = static_cast<std::uint32_t>(rng.next() % spheres);
      auto b = static_cast<std::uint32_t>(rng.next() % spheres);
      while (b == a || placed[b]) b = static_cast<std::uint32_t>((b + 1) % spheres);
      if (!placed[a]) {
        for (int c = 0; c < 3; ++c) x[3 * a + c] = 0.1 * static_cast<double>(k) + (c == 0 ? 0.0 : 1e-3 * c);
        placed[a] = true;
      }
      double d[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      // Overlaps from −0.3 % (apart) to +1 % of r_a + r_b.
      const double gap = (radius[a] + radius[b]) * (1.0 - rng.uniform(-0.003, 0.01));
      for (int c = 0; c < 3; ++c) x[3 * b + c] = x[3 * a + c] + gap * d[c] / len;
      placed[b] = true;
      i.push_back(k % 2 ? b : a);  // either order of i, j
      j.push_back(k % 2 ? a : b);
      // A history: ξ_t of up to 2 µm (large ones slide), S_t and the damping power of a last step.
      for (int c = 0; c < 3; ++c) history.xi[3 * k + c] = rng.uniform(-2e-6, 2e-6);
      if (k % 13 == 6) {  // a pair without a tangential spring yet: |ξ_t| = 0 after the carry
        for (int c = 0; c < 3; ++c) history.xi[3 * k + c] = 0.0;
      }
      history.st_prev[k] = rng.uniform(0, 2e7);
      history.power_prev[k] = rng.uniform(-1, 1);
      if (k % 17 == 8) {  // j flies off i at 50 m/s: the damped normal force pulls (clipped if asked)
        for (int c = 0; c < 3; ++c) {
          const double along = 50.0 * d[c] / len * (k % 2 ? -1.0 : 1.0);
          v_pred[3 * j.back() + c] = v_pred[3 * i.back() + c] + along;
        }
      }
    }
  }

  ContactInput input(double dt) const {
    ContactInput in;
    in.x = x.data();
    in.v = v.data();
    in.w = w.data();
    in.v_pred = v_pred.data();
    in.w_pred = w_pred.data();
    in.radius = radius.data();
    in.mass = mass.data();
    in.inertia = inertia.data();
    in.i = i.data();
    in.j = j.data();
    in.pair = pair;
    in.dt = dt;
    in.increment_dt = dt;
    return in;
  }
};

template <bool Friction, bool Rolling>
void expect_lanes_equal_the_scalar_law(std::size_t n, bool clip) {
  const Case c(n, 20261222 + n, clip);
  const double dt = 6.06e-8;  // paper-80mm's step
  const ContactInput in = c.input(dt);
  Results lanes = c.history, scalar = c.history;
  // The lanes in three ranges (lengths not multiples of 4 or of the 64-pair block).
  const std::size_t cut1 = 37, cut2 = n - 70;
  advance_contacts<Friction, Rolling>(in, lanes.state(), 0, cut1);
  advance_contacts<Friction, Rolling>(in, lanes.state(), cut1, cut2);
  advance_contacts<Friction, Rolling>(in, lanes.state(), cut2, n);
  for (std::size_t k = 0; k < n; ++k) advance_contact_scalar<Friction, Rolling>(in, scalar.state(), k);

  std::size_t differ = 0, sliding = 0;
  auto check = [&](const std::vector<double>& a, const std::vector<double>& b, const char* name) {
    for (std::size_t e = 0; e < a.size(); ++e)
      if (!same(a[e], b[e]) && ++differ <= 5)
        ADD_FAILURE() << name << "[" << e << "]: lanes " << a[e] << ", scalar " << b[e];
  };
  check(lanes.xi, scalar.xi, "xi");
  check(lanes.st_prev, scalar.st_prev, "st_prev");
  check(lanes.power_prev, scalar.power_prev, "power_prev");
  check(lanes.energy, scalar.energy, "energy");
  check(lanes.dissipated, scalar.dissipated, "dissipated");
  check(lanes.force, scalar.force, "force");
  check(lanes.torque_i, scalar.torque_i, "torque_i");
  check(lanes.torque_j, scalar.torque_j, "torque_j");
  if (Rolling) {
    check(lanes.roll_i, scalar.roll_i, "roll_i");
    check(lanes.roll_j, scalar.roll_j, "roll_j");
  }
  EXPECT_EQ(differ, 0u);
  // The branches were taken, judged from the results: apart pairs; Coulomb sliding (touching
  // pairs whose tangential force, the force less its part along n̂, is at the limit μ_s F_n); an
  // attracting damped normal force (negative, or with the clip zero with the friction it limits);
  // with rolling friction, a pressed pair with a zero coefficient (a sphere that does not spin).
  // (The zero tangential springs, k % 13 == 6, leave no mark of their own in the results; the
  // comparison above covers them.)
  std::size_t apart = 0, pulling = 0, still = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double d[3], dd = 0, fn = 0, ft2 = 0;
    for (int e = 0; e < 3; ++e) d[e] = c.x[3 * c.j[k] + e] - c.x[3 * c.i[k] + e], dd += d[e] * d[e];
    const double dist = std::sqrt(dd);
    if (c.radius[c.i[k]] + c.radius[c.j[k]] - dist <= 0) {
      ++apart;
      continue;
    }
    for (int e = 0; e < 3; ++e) fn += scalar.force[3 * k + e] * d[e] / dist;
    for (int e = 0; e < 3; ++e) ft2 += std::pow(scalar.force[3 * k + e] - fn * d[e] / dist, 2);
    const double limit = c.pair.static_friction * fn;
    if (Friction && fn > 0 && std::abs(std::sqrt(ft2) - limit) <= 1e-9 * limit) ++sliding;
    if (clip ? scalar.force[3 * k] == 0 && scalar.force[3 * k + 1] == 0 && scalar.force[3 * k + 2] == 0 : fn < 0)
      ++pulling;
    if (Rolling && fn > 0 && (scalar.roll_i[k] == 0 || scalar.roll_j[k] == 0)) ++still;
  }
  EXPECT_GT(apart, n / 10) << "the cases should include pairs that do not touch";
  if (Rolling) {
    EXPECT_GT(still, 0u) << "the cases should include a pressed pair with a sphere that does not spin";
  }
  if (Friction) {
    EXPECT_GT(sliding, n / 20) << "the cases should include Coulomb sliding";
  }
  EXPECT_GT(pulling, n / 50) << "the cases should include an attracting damped normal force";
}
}  // namespace

class ContactKernel : public ::testing::TestWithParam<bool> {};  // the normal force clipped or not

TEST_P(ContactKernel, FrictionAndRollingLanesEqualTheScalarLawBitForBit) {
  expect_lanes_equal_the_scalar_law<true, true>(1000, GetParam());
}
TEST_P(ContactKernel, FrictionLanesEqualTheScalarLawBitForBit) {
  expect_lanes_equal_the_scalar_law<true, false>(1000, GetParam());
}
TEST_P(ContactKernel, RollingLanesEqualTheScalarLawBitForBit) {
  expect_lanes_equal_the_scalar_law<false, true>(1000, GetParam());
}
TEST_P(ContactKernel, NormalOnlyLanesEqualTheScalarLawBitForBit) {
  expect_lanes_equal_the_scalar_law<false, false>(1000, GetParam());
}
std::string clip_name(const ::testing::TestParamInfo<bool>& p) { return p.param ? "Clipped" : "Unclipped"; }
INSTANTIATE_TEST_SUITE_P(Clip, ContactKernel, ::testing::Values(false, true), clip_name);
