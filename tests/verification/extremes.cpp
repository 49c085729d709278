// Numerical stability at the extremes (docs/speed-accuracy.md): each case either gives a finite, physically
// sensible result, asserted against theory or a conservation law with the tolerance stated, or
// stops with a RunError that names the cause. Small cases built in code (tests/support), so the
// whole file runs in seconds. The long-run drift is in slow_extremes.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
const double rbar = 1.43e-3, rho = 2650;
const std::vector<std::string> unbreakable = {"bond.tensile_strength=1e300", "bond.compressive_strength=1e300",
                                              "bond.shear_strength=1e300"};
const std::vector<std::string> frictionless_elastic = {
    "contact.particle_plate.restitution=1",     "contact.particle_particle.restitution=1",
    "contact.particle_plate.static_friction=0", "contact.particle_particle.static_friction=0",
    "contact.particle_plate.rolling_friction=0", "contact.particle_particle.rolling_friction=0"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double mass_of(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho; }

Assembly cluster(int n, std::uint64_t seed, double jitter = 0.02) { return test::lattice_cluster(n, seed, jitter); }

ImpactSetup impact(double v, double angle, double end_time) {
  ImpactSetup s;
  s.velocity = v;
  s.angle_deg = angle;
  s.end_time = end_time;
  return s;
}

std::int64_t broken(const Engine& e) {
  return e.broken(ebpm::FailureMode::tension) + e.broken(ebpm::FailureMode::compression) +
         e.broken(ebpm::FailureMode::shear);
}

Vec3 momentum(const Engine& e) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < e.mass().size(); ++i) p += e.mass()[i] * e.velocity()[i];
  return p;
}

bool all_finite(const Engine& e) {
  for (std::size_t i = 0; i < e.mass().size(); ++i)
    if (!e.position()[i].allFinite() || !e.velocity()[i].allFinite() || !e.angular_velocity()[i].allFinite())
      return false;
  return true;
}

/// Runs the engine to its end time and returns the plate's impulse on the assembly, J = ΔP (the
/// plate is the only external body).
struct Impulses {
  Vec3 change = Vec3::Zero();
};
Impulses run_with_impulse(Engine& e) {
  const Vec3 p0 = momentum(e);
  e.run();
  return {momentum(e) - p0};
}

// A 27-sphere cluster (jittered) hitting the plate: the workhorse of the cases below.
const Assembly& small_cluster() {
  static const Assembly a = cluster(3, 11);
  return a;
}
}  // namespace

// --- time-step factor ξ around the stable limit (Eq. 16) --------------------------------------
// Found by experiment on this cluster (27 spheres, 54 bonds, unbreakable, 10 m/s normal impact;
// the Rayleigh bound governs: 1.36e-6 s against 2.46e-6 s for the bonds), as the largest ξ whose
// run stays within the default numerics.energy_tolerance 0.05. Max energy error over 100 µs:
//   ξ     0.2     0.4     0.5     0.6     0.65   0.68   0.7    0.75  0.8   1.0   1.1
//   err   7e-4    2.4e-3  5.1e-3  6.9e-3  0.010  0.040  0.064  0.16  0.36  2.7   diverges (1e12)
// (the same over 2 ms: the error is made while the plate contact stiffens the bottom spheres,
// and stays bounded after the rebound up to ξ ≈ 1.05; past that the state blows up). So the
// limit is ξ ≈ 0.69: below it the balance holds, above it the run stops with a RunError naming the
// time-step factor and the advice.
TEST(Extremes, TimeStepFactorJustBelowTheLimitIsStable) {
  const Scene scene = test::paper_scene(unbreakable + std::vector<std::string>{"numerics.time_step_factor=0.6",
                                                                               "numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(10, 90, 1e-4));
  ASSERT_NO_THROW(e.run());
  EXPECT_TRUE(all_finite(e));
  // Measured 6.9e-3: the O(Δt²) error at 12× the step of ξ = 0.05 (7e-4 at ξ = 0.2).
  EXPECT_LT(e.max_energy_error(), 0.01);
  EXPECT_GT(momentum(e)[2], 0.0);  // it has bounced
}

TEST(Extremes, TimeStepFactorAboveTheLimitAbortsNamingTheFactor) {
  for (double xi : {0.75, 1.6}) {  // just above the limit, and far above it (diverging in a few steps)
    const Scene scene = test::paper_scene(unbreakable + std::vector<std::string>{
                                              "numerics.time_step_factor=" + num(xi), "numerics.energy_interval=1e-6"});
    Engine e = impact_engine(scene, small_cluster(), impact(10, 90, 1e-4));
    try {
      e.run();
      ADD_FAILURE() << "xi = " << xi << " ran to the end; max energy error " << e.max_energy_error();
    } catch (const RunError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find("time-step factor " + num(xi) + " is at or above the measured stable limit (0.5-1 on the shipped scenes); try <= 0.3"), std::string::npos)
          << what;
      EXPECT_LT(e.steps(), e.steps_planned());  // it stopped early, not at the end with garbage
    }
  }
}

TEST(Extremes, ANonFiniteStateStopsTheRunBeforeItMoves) {
  // One sphere's velocity or spin made ±inf or NaN (the state of a diverging run): the run stops
  // with a RunError that says so before the first step moves anything (a non-finite position in
  // the cell list would be undefined behaviour), with the energy check unable to (tolerance 1e300).
  const Scene scene = test::paper_scene(std::vector<std::string>{"numerics.energy_tolerance=1e300"});
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 4; ++which) {
    ImpactModel model = make_impact(scene, small_cluster(), impact(10, 90, 1e-4));
    Particles& p = model.particles;
    const std::size_t i = p.size() / 2;
    if (which == 0) p.velocity[i][0] = inf;
    if (which == 1) p.velocity[i][2] = -inf;
    if (which == 2) p.angular_velocity[i][1] = nan;
    if (which == 3) p.angular_velocity[i][0] = inf;
    const ImpactSetup setup = impact(10, 90, 1e-4);
    Engine e(engine_config(scene, setup), model.bounds, std::move(model.particles), std::move(model.bonds),
             std::move(model.walls));
    try {
      e.run();
      ADD_FAILURE() << "case " << which << " ran to the end";
    } catch (const RunError& err) {
      EXPECT_NE(std::string(err.what()).find("a position, velocity or force is not finite"), std::string::npos)
          << err.what();
      EXPECT_EQ(e.steps(), 0) << "case " << which;
    }
  }
}

// --- restitution e = 0 and e = 1 (β = −1 and 0) ------------------------------------------------
TEST(Extremes, RestitutionOneConservesEnergyWithNothingDissipated) {
  const Scene scene = test::paper_scene(frictionless_elastic + unbreakable +
                                        std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(10, 60, 1e-4));
  e.run();
  const auto& last = e.energy().back();
  // β = 0: no damping, no friction, no breakage, so nothing may be booked as dissipated (exact),
  // and kinetic + bond + contact is conserved to the integrator's order (< 1e-3 at ξ = 0.05).
  EXPECT_EQ(last.dissipated, 0.0);
  EXPECT_LT(e.max_energy_error(), 1e-3);
  EXPECT_GT(momentum(e)[2], 0.0);
}

TEST(Extremes, RestitutionZeroIsFiniteAndBalancesEnergy) {
  const Scene scene = test::paper_scene(std::vector<std::string>{"contact.particle_plate.restitution=0",
                                                                 "contact.particle_particle.restitution=0",
                                                                 "numerics.energy_interval=1e-6"} +
                                        unbreakable);
  Engine e = impact_engine(scene, small_cluster(), impact(10, 90, 1e-4));
  e.run();
  EXPECT_TRUE(all_finite(e));
  // Critical damping (β = −1): the energy balance still closes to 1 %, and the damping has
  // dissipated a positive share; the body's normal rebound is below the e = 0.7 rebound.
  EXPECT_LT(e.max_energy_error(), 0.01);
  EXPECT_GT(e.energy().back().dissipated, 0.0);
  const Scene ref_scene = test::paper_scene(unbreakable + std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine ref = impact_engine(ref_scene, small_cluster(), impact(10, 90, 1e-4));
  ref.run();
  EXPECT_LT(momentum(e)[2], momentum(ref)[2]);
}

// --- static friction μ_s = 0 and μ_s large; rolling friction μ_r = 0 -------------------------
// One sphere, oblique impact at 45°, 1 m/s, e = 1 (the tangential laws without the bonds).
namespace {
Engine one_sphere(const std::vector<std::string>& set, double angle, double end_time, const Vec3& spin = Vec3::Zero(),
                  double v = 1) {
  Assembly a = test::make_assembly({Vec3(0, 0, 0)}, {rbar});
  a.angular_velocity = {spin};
  a.has_velocities = true;
  return impact_engine(test::paper_scene(set), a, impact(v, angle, end_time));
}
}  // namespace

TEST(Extremes, ZeroStaticFrictionLeavesTheTangentialVelocityUntouched) {
  Engine e = one_sphere({"contact.particle_plate.static_friction=0", "contact.particle_plate.restitution=1"}, 45, 2e-5);
  EXPECT_FALSE(e.terms().pw_friction);
  e.run();
  const double vt = std::cos(std::numbers::pi / 4);
  EXPECT_EQ(e.velocity()[0][0], vt);  // no tangential force at all: exact
  EXPECT_NEAR(e.velocity()[0][2], vt, 5e-3 * vt);  // e = 1 (as SingleSphere: 0.5 %)
  // Rolling friction acts only on a spinning sphere: ω stays exactly 0.
  EXPECT_EQ(e.angular_velocity()[0].norm(), 0.0);
}

TEST(Extremes, LargeStaticFrictionSticksWithinTheAngularMomentumBound) {
  // μ_s = 1e3: Coulomb never limits, the contact sticks. Angular momentum about the contact
  // point is conserved, so the tangential velocity change is bounded by full reversal of the
  // contact-point velocity: 0 < −Δv_x ≤ (4/7) v_x (solid sphere, I = 2/5 m r²).
  Engine e = one_sphere({"contact.particle_plate.static_friction=1e3", "contact.particle_plate.restitution=1",
                         "contact.particle_plate.rolling_friction=0", "numerics.energy_interval=1e-7"},
                        45, 2e-5);
  e.run();
  const double vt = std::cos(std::numbers::pi / 4), dvx = e.velocity()[0][0] - vt;
  EXPECT_LT(dvx, 0.0);
  EXPECT_LE(-dvx, 4.0 / 7.0 * vt * 1.005);
  // Angular momentum about the contact point, L_y = m r v_x + I ω_y, is conserved (the plate's
  // force acts through that point).
  const double m = mass_of(rbar), I = 0.4 * m * rbar * rbar;
  const double L0 = m * rbar * vt, L1 = m * rbar * e.velocity()[0][0] + I * e.angular_velocity()[0][1];
  EXPECT_NEAR(L1 / L0, 1.0, 0.015);  // the lever arm is r − δ, not r: δ/r ≈ 1 % at the peak
  EXPECT_LT(e.max_energy_error(), 1e-3);
}

TEST(Extremes, ZeroRollingFrictionKeepsASpinExactly) {
  // A sphere settling on the plate under gravity with a spin ω_z about the plate normal: the
  // slip velocity is zero (ω ∥ n̂), so only rolling friction acts on the spin. μ_r = 0: ω_z stays
  // exactly; μ_r = 0.01: dω_z/dt = −μ_r F_n ℓ / I with the mean F_n = m g (momentum balance),
  // i.e. Δω = 2.5 μ_r g t / r, within 5 % (F_n oscillates while the sphere settles).
  const std::vector<std::string> base = {"impact.gravity=[0,0,-9.81]", "numerics.energy_interval=1e-5"};
  const double w0 = 10, t_end = 2e-3;
  Engine off = one_sphere(base + std::vector<std::string>{"contact.particle_plate.rolling_friction=0"}, 90, t_end,
                          Vec3(0, 0, w0), 1e-9);
  EXPECT_FALSE(off.terms().pw_rolling);
  off.run();
  EXPECT_EQ(off.angular_velocity()[0][2], w0);
  Engine on = one_sphere(base + std::vector<std::string>{"contact.particle_plate.rolling_friction=0.01"}, 90, t_end,
                         Vec3(0, 0, w0), 1e-9);
  on.run();
  const double expected = 2.5 * 0.01 * 9.81 * t_end / rbar;
  EXPECT_NEAR((w0 - on.angular_velocity()[0][2]) / expected, 1.0, 0.05);
}

// --- impact speed 0.1 m/s and 200 m/s ---------------------------------------------------------
TEST(Extremes, SlowImpactBreaksNothingAndRebounds) {
  const Scene scene = test::paper_scene({"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(0.1, 90, 4e-4));
  e.run();
  EXPECT_EQ(broken(e), 0);  // 0.1 m/s is far below breakage (the paper's lowest case is 10 m/s)
  EXPECT_GT(momentum(e)[2], 0.0);
  EXPECT_LT(e.max_energy_error(), 1e-3);
}

TEST(Extremes, VeryFastImpactShattersWithAFiniteBalancedState) {
  const Scene scene = test::paper_scene({"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(200, 90, 5e-5));
  e.run();
  EXPECT_TRUE(all_finite(e));
  const double damage = static_cast<double>(broken(e)) / static_cast<double>(small_cluster().bond_count());
  EXPECT_GT(damage, 0.5);  // 200 m/s is 5× the paper's top speed: most bonds fail
  EXPECT_LT(e.max_energy_error(), 0.01);
  // Each step moves a sphere by v Δt ≈ 200 × 7e-8 = 1.4e-5 m ≈ 1 % of r: the contact is resolved.
  EXPECT_LT(200 * e.time_step(), 0.02 * rbar);
}

// --- impact angle 1° (grazing) and 90° ----------------------------------------------------------
TEST(Extremes, GrazingImpactObeysCoulombOnTheTotalImpulse) {
  const Scene scene = test::paper_scene({"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(40, 1, 1e-4));
  const Impulses j = run_with_impulse(e);
  EXPECT_TRUE(all_finite(e));
  // The plate is the only external body: the tangential impulse it gives is at most μ_s times
  // the normal one (2 % for the unclipped damping force, which can pull in the last steps).
  EXPECT_GT(j.change[2], 0.0);
  EXPECT_LE(std::abs(j.change[0]), 0.35 * j.change[2] * 1.02);
  EXPECT_LT(e.max_energy_error(), 0.01);
  EXPECT_GT(momentum(e)[0], 0.0);  // still sliding on at 40 cos 1°
}

TEST(Extremes, NormalImpactOfASymmetricEqualRadiusClusterStaysSymmetric) {
  // Equal radii on an exact lattice: mirror-symmetric in x and y, so a 90° impact must give no
  // tangential momentum (round-off only: 1e-9 of the normal momentum). Unbreakable bonds: a
  // breakage threshold turns a round-off difference between mirror bonds into a step's impulse
  // (measured 6e-6 of p_z with the paper's strengths), which is sensitivity, not asymmetry.
  const Assembly a = cluster(3, 1, 0);
  const Scene scene = test::paper_scene(unbreakable + std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, a, impact(40, 90, 1e-4));
  const Vec3 p0 = momentum(e);
  e.run();
  const Vec3 p = momentum(e);
  EXPECT_LT(std::abs(p[0]), 1e-9 * std::abs(p0[2]));
  EXPECT_LT(std::abs(p[1]), 1e-9 * std::abs(p0[2]));
  EXPECT_GT(p[2], 0.0);
  EXPECT_LT(e.max_energy_error(), 0.01);
}

// --- unbreakable and near-zero bond strengths ---------------------------------------------------
TEST(Extremes, UnbreakableBondsNeverBreakAndConserveEnergy) {
  const Scene scene = test::paper_scene(frictionless_elastic + unbreakable +
                                        std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(60, 60, 1e-4));
  e.run();
  EXPECT_EQ(broken(e), 0);
  EXPECT_LT(e.max_energy_error(), 1e-3);
  // The paper's full dissipative model at the same speed: no break, the balance still closes.
  const Scene lossy = test::paper_scene(unbreakable + std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine f = impact_engine(lossy, small_cluster(), impact(60, 60, 1e-4));
  f.run();
  EXPECT_EQ(broken(f), 0);
  EXPECT_LT(f.max_energy_error(), 0.005);
}

TEST(Extremes, NearZeroStrengthsBreakEveryBondAtFirstContact) {
  const Scene scene = test::paper_scene({"bond.tensile_strength=1e-3", "bond.compressive_strength=1e-3",
                                         "bond.shear_strength=1e-3", "numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(40, 90, 1e-4));
  e.run();
  // The plate force first acts at the end of step 1 (the spheres start tangent to it, F(0) = 0),
  // so the bonds of the bottom spheres first deform, and break, in step 2; the rest break as the
  // spheres collide; by the end no bond is left (D_r = 1).
  double first = 1e300;
  for (double t : e.break_time()) first = std::min(first, t);
  EXPECT_DOUBLE_EQ(first, 2 * e.time_step());
  EXPECT_EQ(broken(e), static_cast<std::int64_t>(small_cluster().bond_count()));
  EXPECT_LT(e.max_energy_error(), 0.01);
}

// --- one particle, two particles, radius ratio 10 ----------------------------------------------
TEST(Extremes, OneFreeParticleUnderGravityFollowsTheParabolaExactly) {
  // No plate, no bonds: velocity Verlet is exact for a constant force (to round-off).
  Engine e = one_sphere({"plate=null", "impact.gravity=[0,0,-9.81]"}, 30, 1e-3, Vec3::Zero(), 3);
  EXPECT_FALSE(e.terms().bonds);
  EXPECT_DOUBLE_EQ(e.time_step(), 0.05 * e.time_step_bounds().rayleigh);
  e.run();
  const double t = e.time(), th = std::numbers::pi / 6;
  EXPECT_NEAR(e.position()[0][0], 3 * std::cos(th) * t, 1e-12);
  EXPECT_NEAR(e.position()[0][2], -3 * std::sin(th) * t - 0.5 * 9.81 * t * t, 1e-12);
  // Round-off accumulates over the ~16,000 kicks: N ε |v| ≈ 5e-12.
  EXPECT_NEAR(e.velocity()[0][2], -3 * std::sin(th) - 9.81 * t, 1e-10);
  // The work of gravity is booked: the balance closes to round-off.
  EXPECT_LT(e.max_energy_error(), 1e-10);
}

namespace {
/// Two unbonded spheres (radii r1, r2) in a head-on collision along x, no plate; returns the
/// relative normal velocity after over before, and the relative momentum change.
std::pair<double, double> collide(double r1, double r2, double e_restitution) {
  const Scene scene = test::paper_scene({"plate=null", "contact.particle_particle.static_friction=0",
                                         "contact.particle_particle.rolling_friction=0",
                                         "contact.particle_particle.restitution=" + std::to_string(e_restitution)});
  Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(r1 + r2 + 1e-6, 0, 0)}, {r1, r2});
  a.velocity = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  a.has_velocities = true;
  Engine e = impact_engine(scene, a, impact(0, 90, 1e-4));
  const Vec3 p0 = momentum(e);
  e.run();
  const double rel = (e.velocity()[1][0] - e.velocity()[0][0]) / 2.0;
  return {rel, (momentum(e) - p0).norm() / (e.mass()[0] * 1.0)};
}
}  // namespace

TEST(Extremes, TwoParticlesCollideWithTheRestitutionAndConserveMomentum) {
  const auto [rel, dp] = collide(rbar, rbar, 0.9);
  EXPECT_NEAR(rel / 0.9, 1.0, 0.005);  // Hertz with unclipped damping: exactly e (0.5 %, Δt)
  EXPECT_LT(dp, 1e-12);                // equal and opposite forces
}

TEST(Extremes, RadiusRatioTenCollisionKeepsRestitutionAndMomentum) {
  const auto [rel, dp] = collide(rbar, 10 * rbar, 0.9);
  EXPECT_NEAR(rel / 0.9, 1.0, 0.005);  // m* and R* are the small sphere's to 1 %: same law
  EXPECT_LT(dp, 1e-12);
}

TEST(Extremes, RadiusRatioTenBondedPairImpactIsStableAndBalanced) {
  // A small sphere bonded on top of one 10× larger: m_min sets Eq. 14's bound; the bond
  // (r_b = λ r_small) is soft against the large mass. Stable, no garbage, balance to 1 %.
  const Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(0, 0, 11 * rbar)}, {10 * rbar, rbar}, {{0, 1}});
  const Scene scene = test::paper_scene(unbreakable + std::vector<std::string>{"numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, a, impact(10, 60, 2e-4));
  e.run();
  EXPECT_TRUE(all_finite(e));
  EXPECT_LT(e.max_energy_error(), 0.01);
  EXPECT_GT(momentum(e)[2], 0.0);
}

// --- bond stiffness far above the particles' (E_b ≫ E) -------------------------------------------
TEST(Extremes, StiffBondsTakeOverTheTimeStepAndStayStable) {
  // E_b = 1000 × E: the bond bound of Eq. 14 falls below the Rayleigh bound (which governs the
  // paper's values), so Δt follows the bonds and the run stays stable and balanced.
  const Scene scene = test::paper_scene(unbreakable + std::vector<std::string>{"bond.youngs_modulus=7e13",
                                                                               "numerics.energy_interval=1e-6"});
  Engine e = impact_engine(scene, small_cluster(), impact(10, 90, 2e-5));
  const auto& b = e.time_step_bounds();
  EXPECT_LT(std::min(b.bond, b.rotational), b.rayleigh);
  EXPECT_DOUBLE_EQ(e.time_step(), 0.05 * std::min({b.bond, b.rotational, b.rayleigh}));
  e.run();
  EXPECT_TRUE(all_finite(e));
  EXPECT_LT(e.max_energy_error(), 0.01);
}

