// The Hertz–Mindlin contact of lib/physics against results that do not restate its formulas:
// Hertz's solution as Johnson writes it (Contact Mechanics, 1985, §4.2: a = (3PR/4E*)^{1/3},
// δ = a²/R), Mindlin's tangential compliance of two spheres (Johnson §7.2, Eq. 7.42:
// δ_t = Q/(8a) Σ (2 − ν_i)/G_i with G = E/(2(1 + ν))), the work of the force, the restitution of
// a spring-dashpot with damping ratio ζ = −β (e = exp(−πζ/√(1 − ζ²))), and the elastic impact
// duration of a sphere (Johnson Eq. 11.24, t = 2.868 (m²/(R E*² v))^{1/5}) from a GSL odeiv2
// integration of the law's own force. docs/physics.md ("Contacts") states the law.
#include <gtest/gtest.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <numbers>

#include "physics/hertz_mindlin.hpp"
#include "physics/time_step.hpp"

using namespace dembreak;

namespace {
// The paper's particle (glass-like, Table 2) on its plate (steel, Table 3): E, ν.
constexpr double E1 = 70e9, nu1 = 0.25, E2 = 200e9, nu2 = 0.25;
constexpr double r1 = 1.43e-3, r2 = 1.15e-3, rho = 2650;

double mass(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho; }

hm::Pair sphere_pair(double restitution) {
  hm::Pair p;
  p.E_star = hm::effective_modulus(E1, nu1, E1, nu1);
  p.G_star = hm::effective_shear_modulus(E1, nu1, E1, nu1);
  p.R_star = r1 * r2 / (r1 + r2);
  p.m_star = mass(r1) * mass(r2) / (mass(r1) + mass(r2));
  p.beta = hm::damping_ratio(restitution);
  return p;
}

/// One normal impact at v0 under the law's normal force, integrated with GSL rk8pd (relative and
/// absolute tolerances 1e-12 on δ, v), sampled every t_c/2000; the exit (δ = 0) is located by
/// linear interpolation between samples. Returns {outgoing speed / v0, contact time}.
struct Impact {
  double restitution, duration;
};
Impact normal_impact(const hm::Pair& p, double v0) {
  struct State {
    const hm::Pair* p;
  } s{&p};
  auto rhs = [](double, const double y[], double dydt[], void* params) -> int {
    const auto* st = static_cast<const State*>(params);
    const double overlap = y[0], approach = y[1];  // δ and dδ/dt; v_n = −dδ/dt
    const double f = overlap > 0 ? hm::normal_force(*st->p, overlap, -approach).total : 0.0;
    dydt[0] = approach;
    dydt[1] = -f / st->p->m_star;
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 2, &s};
  // Johnson's duration sets the scale of the step.
  const double tc = 2.868 * std::pow(p.m_star * p.m_star / (p.R_star * p.E_star * p.E_star * v0), 0.2);
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, tc * 1e-6, 1e-12, 1e-12);
  double y[2] = {0, v0}, t = 0;
  const double dt = tc / 2000;
  Impact out{std::nan(""), std::nan("")};
  for (int k = 1; k < 20000; ++k) {
    const double y_old[2] = {y[0], y[1]}, t_old = t;
    if (gsl_odeiv2_driver_apply(drv, &t, k * dt, y) != GSL_SUCCESS) break;
    if (k > 1 && y[0] <= 0) {
      const double w = y_old[0] / (y_old[0] - y[0]);  // δ = 0 between the two samples
      out = {-(y_old[1] + w * (y[1] - y_old[1])) / v0, t_old + w * (t - t_old)};
      break;
    }
  }
  gsl_odeiv2_driver_free(drv);
  return out;
}
}  // namespace

TEST(HertzMindlin, DampingRatioGivesTheRestitutionOfASpringDashpot) {
  // ζ = −β; a linear spring-dashpot with damping ratio ζ rebounds with e = exp(−πζ/√(1 − ζ²)).
  for (double e : {0.1, 0.5, 0.7, 0.9, 0.99}) {
    const double zeta = -hm::damping_ratio(e);
    EXPECT_NEAR(std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), e, 1e-14) << e;
  }
  EXPECT_EQ(hm::damping_ratio(1.0), 0.0);    // no damping
  EXPECT_EQ(hm::damping_ratio(0.0), -1.0);   // the limit e → 0: critical damping
  EXPECT_NEAR(hm::damping_ratio(1e-300), -1.0, 0.01);  // continuous towards it
}

TEST(HertzMindlin, NormalForceIsHertzAsJohnsonWritesIt) {
  // Johnson §4.2: 1/E* = Σ (1 − ν²)/E, 1/R = 1/R₁ + 1/R₂; for a load P, a = (3PR/4E*)^{1/3} and
  // δ = a²/R. The law at that δ must give P back (rounding only: 1e-13 relative).
  const double e_star = 1 / ((1 - nu1 * nu1) / E1 + (1 - nu1 * nu1) / E1);
  const double R = 1 / (1 / r1 + 1 / r2);
  const hm::Pair p = sphere_pair(1.0);
  EXPECT_NEAR(p.E_star, e_star, 1e-13 * e_star);
  for (double P : {1e-3, 1.0, 50.0, 2000.0}) {
    const double a = std::cbrt(3 * P * R / (4 * e_star));
    const double delta = a * a / R;
    const auto n = hm::normal_force(p, delta, 0.0);
    EXPECT_NEAR(n.elastic, P, 1e-13 * P) << P;
    EXPECT_EQ(n.total, n.elastic);  // no velocity, no damping
    // P ∝ δ^{3/2}, so the contact stiffness dP/dδ = 3P/(2δ) (= 2E*a, Johnson Eq. 4.23).
    EXPECT_NEAR(n.stiffness, 1.5 * P / delta, 1e-12 * n.stiffness) << P;
    // The work of the force up to δ: ∫ P dδ = 2/5 P δ.
    EXPECT_NEAR(hm::normal_energy(p, delta), 0.4 * P * delta, 1e-12 * P * delta) << P;
  }
}

TEST(HertzMindlin, PlateIsTheLimitOfAnInfiniteSecondBody) {
  // Sphere on a flat (Johnson §4.2 with R₂ → ∞): R = r, and E* from both materials.
  const double e_star = 1 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
  hm::Pair p;
  p.E_star = hm::effective_modulus(E1, nu1, E2, nu2);
  p.R_star = r1;
  EXPECT_NEAR(p.E_star, e_star, 1e-13 * e_star);
  const double P = 10.0, a = std::cbrt(3 * P * r1 / (4 * e_star));
  EXPECT_NEAR(hm::normal_force(p, a * a / r1, 0.0).elastic, P, 1e-13 * P);
}

TEST(HertzMindlin, TangentialStiffnessIsMindlins) {
  // Johnson Eq. 7.42: δ_t = Q/(8a) [(2 − ν₁)/G₁ + (2 − ν₂)/G₂], so S_t = 8a / Σ (2 − ν_i)/G_i with
  // G_i = E_i/(2(1 + ν_i)) and a = √(R δ).
  const double G1 = E1 / (2 * (1 + nu1)), G2 = E2 / (2 * (1 + nu2));
  hm::Pair p;
  p.G_star = hm::effective_shear_modulus(E1, nu1, E2, nu2);
  p.R_star = r1;
  for (double delta : {1e-9, 1e-7, 1e-5}) {
    const double a = std::sqrt(r1 * delta);
    const double expected = 8 * a / ((2 - nu1) / G1 + (2 - nu2) / G2);
    EXPECT_NEAR(hm::tangential_stiffness(p, delta), expected, 1e-13 * expected) << delta;
  }
}

TEST(HertzMindlin, ElasticImpactLastsJohnsonsDuration) {
  // e = 1: the duration of a Hertz impact, t = 2.868 (m*²/(R* E*² v))^{1/5} (Johnson Eq. 11.24;
  // 2.868 is the integral's value to four digits, so 2e-4 relative; measured 9.3e-5), and the
  // sphere leaves at v0.
  const hm::Pair p = sphere_pair(1.0);
  for (double v0 : {0.1, 10.0, 60.0}) {
    const Impact i = normal_impact(p, v0);
    const double tc = 2.868 * std::pow(p.m_star * p.m_star / (p.R_star * p.E_star * p.E_star * v0), 0.2);
    EXPECT_NEAR(i.duration, tc, 2e-4 * tc) << v0;
    EXPECT_NEAR(i.restitution, 1.0, 1e-8) << v0;  // measured 5e-10: the exit interpolation
  }
}

TEST(HertzMindlin, DampedImpactReboundsWithTheRestitution) {
  // The unclipped EDEM damping gives the rebound speed e v0 at every impact speed (Antypov &
  // Elliott 2011); integrated here with GSL, independent of any engine. Measured within 3e-6 of e
  // (the linear interpolation of the exit between samples t_c/2000 apart, where the damping still
  // acts); 2e-5 bounds it.
  for (double e : {0.3, 0.7, 0.9}) {
    for (double v0 : {0.5, 20.0}) {
      const Impact i = normal_impact(sphere_pair(e), v0);
      EXPECT_NEAR(i.restitution, e, 2e-5) << e << " " << v0;
    }
  }
  // Damping opposes approach: repulsion while approaching (v_n < 0), attraction while leaving.
  const hm::Pair p = sphere_pair(0.7);
  EXPECT_GT(hm::normal_force(p, 1e-6, -1.0).damping, 0.0);
  EXPECT_LT(hm::normal_force(p, 1e-6, 1.0).damping, 0.0);
  // Unclipped by default (a net pull late in the rebound); clipped when the scene asks.
  hm::Pair clipped = p;
  EXPECT_LT(hm::normal_force(p, 1e-9, 1e3).total, 0.0);
  clipped.clip_normal_force = true;
  EXPECT_EQ(hm::normal_force(clipped, 1e-9, 1e3).total, 0.0);
}

TEST(HertzMindlin, CoulombLimitResetsTheSpring) {
  hm::Pair p = sphere_pair(0.9);
  p.static_friction = 0.3;
  const double st = hm::tangential_stiffness(p, 1e-6);
  Vec3 xi(1e-6, 0, 0);
  const double fn = 1.0;
  const auto t = hm::tangential_force(p, st, xi, Vec3(0.1, 0, 0), fn);
  EXPECT_TRUE(t.sliding);
  EXPECT_NEAR(t.force.norm(), 0.3 * fn, 1e-12);  // on the Coulomb limit μ F_n
  EXPECT_LT(t.force.x(), 0.0);                   // against the slip
  EXPECT_NEAR((-st * xi + t.damping - t.force).norm(), 0.0, 1e-12);  // spring + damping = limit
  EXPECT_LT(xi.norm(), 1e-6);  // the spring was shortened to the limit
  Vec3 small(1e-12, 0, 0);
  const auto stick = hm::tangential_force(p, st, small, Vec3::Zero(), fn);
  EXPECT_FALSE(stick.sliding);
  EXPECT_NEAR(stick.force.x(), -st * 1e-12, 1e-24);  // below the limit: the spring alone
  Vec3 any(1e-9, 0, 0);
  EXPECT_EQ(hm::tangential_force(p, st, any, Vec3::Zero(), -1.0).force.norm(), 0.0);  // no friction in tension
}

TEST(HertzMindlin, RollingTorqueNeverReversesSpin) {
  // EDEM's constant directional torque μ_r F_n ℓ against ω, capped at I|ω|/Δt.
  const Vec3 w(0, 10, 0);
  const Vec3 t = hm::rolling_torque(0.01, 5.0, 1e-3, w, 1e-11, 1e-7);
  EXPECT_NEAR(t.norm(), std::min(0.01 * 5.0 * 1e-3, 1e-11 * 10 / 1e-7), 1e-15);
  EXPECT_LT(t.dot(w), 0.0);
  const Vec3 capped = hm::rolling_torque(0.01, 5.0, 1e-3, Vec3(0, 1e-6, 0), 1e-11, 1e-7);
  EXPECT_NEAR(capped.norm(), 1e-11 * 1e-6 / 1e-7, 1e-20);  // |ΔωΔt| = |ω|: stops, does not reverse
  EXPECT_EQ(hm::rolling_torque(0.01, 5.0, 1e-3, Vec3::Zero(), 1e-11, 1e-7).norm(), 0.0);
}

TEST(TimeStep, RayleighOfThePaper) {
  // Eq. 16 for r_min = 1.15 mm, ρ = 2650, E = 70 GPa, ν = 0.25; ×ξ = 0.05 → 6.06e-8 s, the value
  // the paper gives (docs/physics.md, "Time step"); its three digits set the tolerance.
  EXPECT_NEAR(0.05 * rayleigh_time_step(1.15e-3, 2650, 70e9, 0.25), 6.06e-8, 0.005e-8);
}
