// Pure Hertz–Mindlin functions against their closed forms (DESIGN §4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/hertz_mindlin.hpp"
#include "physics/time_step.hpp"

using namespace dembreak;

TEST(HertzMindlin, DampingRatioLimits) {
  EXPECT_DOUBLE_EQ(hm::damping_ratio(1.0), 0.0);
  EXPECT_DOUBLE_EQ(hm::damping_ratio(0.0), -1.0);
  const double e = 0.7, l = std::log(e);
  EXPECT_DOUBLE_EQ(hm::damping_ratio(e), l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi));
  EXPECT_NEAR(hm::damping_ratio(1e-300), -1.0, 0.01);  // continuous towards e = 0
}

TEST(HertzMindlin, NormalForceStiffnessAndEnergy) {
  hm::Pair p;
  p.E_star = hm::effective_modulus(70e9, 0.25, 200e9, 0.25);
  EXPECT_NEAR(p.E_star, 1.0 / (0.9375 / 70e9 + 0.9375 / 200e9), 1e-6 * p.E_star);
  p.R_star = 1e-3;
  p.m_star = 1e-5;
  p.beta = hm::damping_ratio(0.7);
  const double d = 1e-6;
  const auto n = hm::normal_force(p, d, 0.0);
  EXPECT_NEAR(n.elastic, 4.0 / 3.0 * p.E_star * std::sqrt(p.R_star) * std::pow(d, 1.5), 1e-9 * n.elastic);
  EXPECT_NEAR(n.stiffness, 2 * p.E_star * std::sqrt(p.R_star * d), 1e-9 * n.stiffness);
  // S_n is dF/dδ (central difference, error O(h²)).
  const double h = 1e-10;
  EXPECT_NEAR((hm::normal_force(p, d + h, 0).elastic - hm::normal_force(p, d - h, 0).elastic) / (2 * h), n.stiffness,
              1e-6 * n.stiffness);
  // Energy is the integral of the force: d/dδ (8/15 E* √R* δ^{5/2}) = F.
  EXPECT_NEAR((hm::normal_energy(p, d + h) - hm::normal_energy(p, d - h)) / (2 * h), n.elastic, 1e-6 * n.elastic);
  // Damping opposes approach (v_n < 0 → extra repulsion).
  EXPECT_GT(hm::normal_force(p, d, -1.0).damping, 0.0);
  EXPECT_NEAR(hm::normal_force(p, d, -1.0).damping, 2 * std::sqrt(5.0 / 6.0) * -p.beta * std::sqrt(n.stiffness * p.m_star),
              1e-9);
  // Unclipped by default; clipped when asked.
  EXPECT_LT(hm::normal_force(p, d, 1e3).total, 0.0);
  p.clip_normal_force = true;
  EXPECT_EQ(hm::normal_force(p, d, 1e3).total, 0.0);
}

TEST(HertzMindlin, CoulombLimitResetsTheSpring) {
  hm::Pair p;
  p.E_star = 40e9;
  p.G_star = 15e9;
  p.R_star = 1e-3;
  p.m_star = 1e-5;
  p.beta = hm::damping_ratio(0.9);
  p.static_friction = 0.3;
  const double st = hm::tangential_stiffness(p, 1e-6);
  Vec3 xi(1e-6, 0, 0);
  const double fn = 1.0;
  const auto t = hm::tangential_force(p, st, xi, Vec3(0.1, 0, 0), fn);
  EXPECT_TRUE(t.sliding);
  EXPECT_NEAR(t.force.norm(), 0.3 * fn, 1e-12);
  EXPECT_NEAR((-st * xi + t.damping - t.force).norm(), 0.0, 1e-12);  // spring + damping = limit
  EXPECT_LT(xi.norm(), 1e-6);  // the spring was shortened to the limit
  Vec3 small(1e-12, 0, 0);
  EXPECT_FALSE(hm::tangential_force(p, st, small, Vec3::Zero(), fn).sliding);
  Vec3 any(1e-9, 0, 0);
  EXPECT_EQ(hm::tangential_force(p, st, any, Vec3::Zero(), -1.0).force.norm(), 0.0);  // no friction in tension
}

TEST(HertzMindlin, RollingTorqueNeverReversesSpin) {
  const Vec3 w(0, 10, 0);
  const Vec3 t = hm::rolling_torque(0.01, 5.0, 1e-3, w, 1e-11, 1e-7);
  EXPECT_NEAR(t.norm(), std::min(0.01 * 5.0 * 1e-3, 1e-11 * 10 / 1e-7), 1e-15);
  EXPECT_LT(t.dot(w), 0.0);
  const Vec3 capped = hm::rolling_torque(0.01, 5.0, 1e-3, Vec3(0, 1e-6, 0), 1e-11, 1e-7);
  EXPECT_NEAR(capped.norm(), 1e-11 * 1e-6 / 1e-7, 1e-20);  // |ΔωΔt| = |ω|: stops, does not reverse
  EXPECT_EQ(hm::rolling_torque(0.01, 5.0, 1e-3, Vec3::Zero(), 1e-11, 1e-7).norm(), 0.0);
}

TEST(TimeStep, RayleighOfThePaper) {
  // Eq. 16 for r_min = 1.15 mm, ρ = 2650, E = 70 GPa, ν = 0.25; ×ξ = 0.05 → 6.06e-8 s (DESIGN §4).
  EXPECT_NEAR(0.05 * rayleigh_time_step(1.15e-3, 2650, 70e9, 0.25), 6.06e-8, 0.005e-8);
}
