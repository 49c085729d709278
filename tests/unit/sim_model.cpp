// The pure set-up of a run (sim/model.hpp) and the energy ledger (sim/energy_ledger.hpp), each
// without an Engine: masses, the time-step bounds of Eqs 14–16 against their closed forms for one
// bond, the strength draw, and the balance arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "sim/energy_ledger.hpp"
#include "sim/model.hpp"
#include "sim/wall.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
const double pi = std::numbers::pi;
}

TEST(Model, ParticleMassAndInertiaOfASphere) {
  const Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {1e-3, 2e-3});
  const Particles p = make_particles(a, 2650);
  for (std::size_t i = 0; i < 2; ++i) {
    const double r = a.radius[i], m = 4.0 / 3.0 * pi * std::pow(r, 3) * 2650;
    EXPECT_NEAR(p.mass[i], m, 1e-14 * m);
    EXPECT_NEAR(p.inertia[i], 0.4 * m * r * r, 1e-14 * m * r * r);
  }
}

TEST(Model, EmptyAssemblyIsAnInputError) {
  EXPECT_THROW(make_particles(Assembly{}, 2650), InputError);
}

// One bond between equal spheres: Eq. 14 with K_max = max(E A / L, 12 E I / (L³ (1 + φ))), Eq. 15
// with K_rot,max = max(G J / L, E I (4 + φ) / (L (1 + φ))), Eq. 16 the Rayleigh step, each from
// the beam formulas written out here (not ebpm::make_stiffness).
TEST(Model, TimeStepBoundsOfOneBondMatchTheBeamFormulas) {
  const Scene scene = test::paper_scene();
  const double r = 1.43e-3, L = 2 * r;
  const Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(L, 0, 0)}, {r, r}, {{0, 1}}, 0.5);
  const Particles p = make_particles(a, scene.particle.density);
  const BondSet bonds = make_bonds(a, scene.bond, 1, p.position);
  const TimeStepBounds t = time_step_bounds(p, bonds, scene.particle, scene.bond);

  const double E = scene.bond.youngs_modulus, nu = scene.bond.poisson_ratio, fs = scene.bond.shear_form_factor;
  const double rb = 0.5 * r, A = pi * rb * rb, I = pi * std::pow(rb, 4) / 4, G = E / (2 * (1 + nu));
  const double phi = 12 * fs * E * I / (G * A * L * L);
  const double m = 4.0 / 3.0 * pi * r * r * r * scene.particle.density, inertia = 0.4 * m * r * r;
  const double k = std::max(E * A / L, 12 * E * I / (L * L * L * (1 + phi)));
  const double k_rot = std::max(G * 2 * I / L, E * I * (4 + phi) / (L * (1 + phi)));
  EXPECT_NEAR(t.bond, 2 * std::sqrt(m / k), 1e-12 * t.bond);
  EXPECT_NEAR(t.rotational, 2 * std::sqrt(inertia / k_rot), 1e-12 * t.rotational);
  const double Gp = scene.particle.youngs_modulus / (2 * (1 + scene.particle.poisson_ratio));
  const double rayleigh =
      pi * r * std::sqrt(scene.particle.density / Gp) / (0.1631 * scene.particle.poisson_ratio + 0.8766);
  EXPECT_NEAR(t.rayleigh, rayleigh, 1e-12 * rayleigh);
  EXPECT_EQ(t.critical(), std::min({t.bond, t.rotational, t.rayleigh}));
}

TEST(Model, NoBondsLeaveOnlyTheRayleighBound) {
  const Scene scene = test::paper_scene();
  const Assembly a = test::make_assembly({Vec3(0, 0, 0)}, {1e-3});
  const Particles p = make_particles(a, scene.particle.density);
  const TimeStepBounds t = time_step_bounds(p, make_bonds(a, scene.bond, 1, p.position), scene.particle, scene.bond);
  EXPECT_TRUE(std::isinf(t.bond));
  EXPECT_TRUE(std::isinf(t.rotational));
  EXPECT_EQ(t.critical(), t.rayleigh);
}

// Strengths: exactly the means without scatter; with cov 0.2 over 20,000 bonds, the sample mean
// and cov within 4 standard errors of the truncated normal's (truncation at 0 is 5 sd away).
TEST(Model, StrengthDrawHasTheScenesMeanAndScatter) {
  Scene scene = test::paper_scene();
  Vec3Array x;
  std::vector<double> r;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 20001; ++i) {
    x.push_back(Vec3(2e-3 * i, 0, 0));
    r.push_back(1e-3);
    if (i > 0) pairs.emplace_back(i - 1, i);
  }
  const Assembly a = test::make_assembly(x, r, pairs);
  const BondSet exact = make_bonds(a, scene.bond, 1, a.position);
  for (const auto& s : exact.strength) {
    EXPECT_EQ(s.tensile, scene.bond.tensile_strength);
    EXPECT_EQ(s.shear, scene.bond.shear_strength);
  }
  scene.bond.strength_cov = 0.2;
  const BondSet drawn = make_bonds(a, scene.bond, 7, a.position);
  double sum = 0, sum2 = 0;
  for (const auto& s : drawn.strength) {
    sum += s.tensile;
    sum2 += s.tensile * s.tensile;
  }
  const double n = static_cast<double>(drawn.size()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double S = scene.bond.tensile_strength;
  EXPECT_NEAR(mean, S, 4 * 0.2 * S / std::sqrt(n));
  EXPECT_NEAR(sd / S, 0.2, 4 * 0.2 / std::sqrt(2 * n));
}

TEST(EnergyLedger, TotalsErrorsAndTheReference) {
  EnergyLedger ledger;
  EnergySample s0;
  s0.kinetic = 10;
  EXPECT_EQ(ledger.record(s0), 0);
  EXPECT_EQ(ledger.first().total, 10);
  EnergySample s1;  // 10 J of kinetic energy became 6 bond + 3 contact + 0.5 dissipated: 0.5 J missing
  s1.kinetic = 0.5;
  s1.bond = 6;
  s1.contact = 3;
  s1.dissipated = 0;
  EXPECT_DOUBLE_EQ(ledger.record(s1), 0.5 / 10);
  EnergySample s2;  // 2 J of work done on the system: the scale is E_kin(0) + |W| = 12 J
  s2.kinetic = 12;
  s2.work = 2;
  EXPECT_DOUBLE_EQ(ledger.record(s2), 0.0);
  EXPECT_DOUBLE_EQ(ledger.samples().back().total, 10);
  EXPECT_DOUBLE_EQ(ledger.max_error(), 0.05);
}

// The platen drive: travel is the integral of speed_at (trapezoidal rule on a fine grid; the
// integrand is piecewise linear, so the rule is exact up to rounding away from the kink).
TEST(Wall, TravelIsTheIntegralOfTheRampedSpeed) {
  PlanarWall w;
  w.speed = 0.05;
  w.ramp_time = 2e-4;
  EXPECT_EQ(w.speed_at(0), 0);
  EXPECT_DOUBLE_EQ(w.speed_at(1e-4), 0.025);
  EXPECT_EQ(w.speed_at(5e-4), 0.05);
  double integral = 0;
  const int k = 200000;
  const double T = 1e-3, h = T / k;
  for (int i = 0; i < k; ++i) integral += 0.5 * h * (w.speed_at(i * h) + w.speed_at((i + 1) * h));
  EXPECT_NEAR(w.travel(T), integral, 1e-12);
  EXPECT_DOUBLE_EQ(w.travel(T), 0.05 * (T - 1e-4));
  EXPECT_FALSE(PlanarWall{}.moving());
  EXPECT_EQ(PlanarWall{}.travel(1.0), 0);
}
