// The tangential spring step shared by pair and wall contacts (physics/tangential.hpp) against
// what it must be: no loss while sticking (the spring's work is its stored energy), the Coulomb
// work μ F_n |Δs| while sliding, and the Mindlin stiffness 8 G* √(R* δ).
#include <gtest/gtest.h>

#include <cmath>

#include "physics/tangential.hpp"

using namespace dembreak;

namespace {
hm::Pair pair() {
  hm::Pair p;
  p.E_star = 1e10;
  p.G_star = 4e9;
  p.R_star = 1e-3;
  p.m_star = 1e-5;
  p.beta = 0;  // e = 1: no damping, so the spring alone decides
  p.static_friction = 0.5;
  return p;
}
}  // namespace

TEST(Tangential, SpringLossVanishesAtConstantStiffness) {
  const Vec3 xi_old(1e-7, -2e-7, 0), ds(3e-8, 1e-8, 0);
  const double S = 2.5e5;
  // Sticking: ξ_new = ξ_old + Δs exactly, so the trapezoidal work equals the energy change.
  EXPECT_NEAR(hm::spring_loss(S, xi_old, S, xi_old + ds, ds), 0, 1e-15 * S * xi_old.squaredNorm());
}

TEST(Tangential, StickingStepStoresTheSpringEnergy) {
  const hm::Pair p = pair();
  const double delta = 1e-6, Fn = 1.0;
  const double S = 8 * p.G_star * std::sqrt(p.R_star * delta);  // Mindlin
  Vec3 xi = Vec3::Zero();
  double st_prev = S;
  hm::StepEnergy e;
  const Vec3 ds(1e-9, 0, 0);  // |S ξ| = 0.019 N, far below μ F_n = 0.5 N
  const Vec3 f = hm::tangential_step(p, delta, Fn, ds, Vec3::Zero(), xi, st_prev, e);
  EXPECT_NEAR(st_prev, S, 1e-12 * S);
  EXPECT_NEAR(f[0], -S * 1e-9, 1e-12 * S * 1e-9);
  EXPECT_NEAR(e.energy, 0.5 * S * 1e-18, 1e-12 * S * 1e-18);
  EXPECT_NEAR(e.loss, 0, 1e-12 * S * 1e-18);
}

TEST(Tangential, SlidingStepLosesTheCoulombWork) {
  const hm::Pair p = pair();
  const double delta = 1e-6, Fn = 1.0;
  const double S = 8 * p.G_star * std::sqrt(p.R_star * delta), limit = p.static_friction * Fn;
  Vec3 xi(limit / S, 0, 0);  // at the limit already
  double st_prev = S;
  hm::StepEnergy e;
  const Vec3 ds(1e-7, 0, 0);
  const Vec3 f = hm::tangential_step(p, delta, Fn, ds, Vec3::Zero(), xi, st_prev, e);
  EXPECT_NEAR(f.norm(), limit, 1e-12 * limit);
  EXPECT_NEAR(xi[0], limit / S, 1e-12 * limit / S);
  EXPECT_NEAR(e.loss, limit * ds[0], 1e-9 * limit * ds[0]);
}
