// Two bonded spheres with no plate (docs/physics.md "Bonds"): free vibration periods
// against beam theory and the linear 12-DOF eigenproblem, failure times against the analytic
// motion, each failure mode, and the paper's time step (Eqs 14–16).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "physics/ebpm.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
const double r = 1.43e-3, rho = 2650, L = 2 * r;
const double mass = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho, inertia = 0.4 * mass * r * r;

Scene free_scene(std::vector<std::string> extra = {}) {
  extra.push_back("plate=null");
  extra.push_back("numerics.energy_interval=1e-7");
  return test::paper_scene(extra);
}

/// A bonded pair along x with velocities ±v_b/2 and spins ±w_b/2 (B gets the + sign).
Assembly pair(const Vec3& v_b, const Vec3& w_b) {
  Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(L, 0, 0)}, {r, r}, {{0, 1}});
  a.velocity = {-0.5 * v_b, 0.5 * v_b};
  a.angular_velocity = {-0.5 * w_b, 0.5 * w_b};
  a.has_velocities = true;
  return a;
}

ImpactSetup still(double end_time = 1) {
  ImpactSetup s;
  s.velocity = 0;
  s.angle_deg = 90;
  s.end_time = end_time;
  return s;
}

/// Period of a signal from its upward zero crossings (linear interpolation), over `crossings`.
double period(Engine& engine, const std::function<double(const Engine&)>& signal, int crossings) {
  double prev = signal(engine), t_prev = engine.time();
  std::vector<double> ups;
  for (int step = 0; step < 2000000 && static_cast<int>(ups.size()) < crossings + 1; ++step) {
    engine.step();
    const double s = signal(engine);
    if (prev < 0 && s >= 0) ups.push_back(t_prev + (engine.time() - t_prev) * (-prev) / (s - prev));
    prev = s;
    t_prev = engine.time();
  }
  return (ups.back() - ups.front()) / crossings;
}
}  // namespace

TEST(BondedPair, AxialVibrationPeriod) {
  const Scene scene = free_scene();
  Engine e = impact_engine(scene, pair(Vec3(0.01, 0, 0), Vec3::Zero()), still());
  const double ka = e.bond_stiffness(0).axial;
  const double T = 2 * std::numbers::pi / std::sqrt(2 * ka / mass);  // reduced mass m/2
  const double measured = period(e, [](const Engine& s) { return s.velocity()[1][0] - s.velocity()[0][0]; }, 5);
  EXPECT_NEAR(measured / T, 1.0, 0.01);
  // The axial load is k_a times the actual extension (checked at the end of the run).
  const double stretch = (e.position()[1] - e.position()[0]).norm() - L;
  EXPECT_NEAR(e.bond_load(0)[ebpm::B_F], ka * stretch, 1e-3 * ka * 1e-9 + 1e-6 * std::abs(ka * stretch));
}

TEST(BondedPair, TorsionalVibrationPeriod) {
  const Scene scene = free_scene();
  Engine e = impact_engine(scene, pair(Vec3::Zero(), Vec3(10, 0, 0)), still());
  const double kt = e.bond_stiffness(0).torsional;
  const double T = 2 * std::numbers::pi / std::sqrt(2 * kt / inertia);
  const double measured =
      period(e, [](const Engine& s) { return s.angular_velocity()[1][0] - s.angular_velocity()[0][0]; }, 5);
  EXPECT_NEAR(measured / T, 1.0, 0.01);
}

TEST(BondedPair, BendingModesMatchTheLinearEigenproblem) {
  // The x–y bending block of K (u_y, θ_z of A and B) with the masses: two rigid modes and two
  // vibration modes. Start the pair in each vibration mode (velocities = the mode shape) and
  // measure its period; the φ shear term of Eq. 6 enters both.
  const Scene scene = free_scene();
  const auto k = ebpm::make_stiffness(28e9, 0.2, 0.5 * r, L, 10.0 / 9.0);
  const auto flat = ebpm::stiffness_matrix(k);
  const int dof[4] = {1, 5, 7, 11};
  Eigen::Matrix4d K, M = Eigen::Vector4d(mass, inertia, mass, inertia).asDiagonal();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) K(i, j) = flat[static_cast<std::size_t>(12 * dof[i] + dof[j])];
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix4d> eig(K, M);
  int modes = 0;
  for (int m = 0; m < 4; ++m) {
    const double w2 = eig.eigenvalues()[m];
    if (w2 < 1e-6 * eig.eigenvalues().maxCoeff()) continue;  // rigid modes
    ++modes;
    const Eigen::Vector4d shape = eig.eigenvectors().col(m);
    const double amp = 1e-3 / shape.cwiseAbs().maxCoeff();
    Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(L, 0, 0)}, {r, r}, {{0, 1}});
    a.velocity = {Vec3(0, amp * shape[0], 0), Vec3(0, amp * shape[2], 0)};
    a.angular_velocity = {Vec3(0, 0, amp * shape[1]), Vec3(0, 0, amp * shape[3])};
    a.has_velocities = true;
    Engine e = impact_engine(scene, a, still());
    const double T = 2 * std::numbers::pi / std::sqrt(w2);
    const double measured = period(e, [](const Engine& s) { return s.angular_velocity()[1][2]; }, 4);
    EXPECT_NEAR(measured / T, 1.0, 0.01) << "mode " << m;
  }
  EXPECT_EQ(modes, 2);
}

TEST(BondedPair, TensionFailureAtThePredictedTime) {
  // Pulled apart at relative speed u: extension x(t) = (u/ω) sin ωt, ω = √(2 k_a/m); σ_T = k_a x / A
  // (no moment) reaches S_T = 60 MPa at t_b = asin(S_T A ω / (u k_a)) / ω.
  const Scene scene = free_scene();
  const double u = 8.0;
  Engine e = impact_engine(scene, pair(Vec3(u, 0, 0), Vec3::Zero()), still(2e-5));
  const auto k = e.bond_stiffness(0);
  const double w = std::sqrt(2 * k.axial / mass);
  const double arg = 60e6 * k.area * w / (u * k.axial);
  ASSERT_LT(arg, 1.0);
  const double t_b = std::asin(arg) / w;
  e.run();
  EXPECT_EQ(e.failure_mode()[0], static_cast<std::int8_t>(ebpm::FailureMode::tension));
  EXPECT_NEAR(e.break_time()[0], t_b, 1.0 * e.time_step());
  EXPECT_EQ(e.broken(ebpm::FailureMode::tension), 1);
}

TEST(BondedPair, CompressionFailureAtThePredictedTime) {
  const Scene scene = free_scene({"bond.compressive_strength=60e6"});
  const double u = 8.0;
  Engine e = impact_engine(scene, pair(Vec3(-u, 0, 0), Vec3::Zero()), still(2e-5));
  const auto k = e.bond_stiffness(0);
  const double w = std::sqrt(2 * k.axial / mass);
  const double t_b = std::asin(60e6 * k.area * w / (u * k.axial)) / w;
  e.run();
  EXPECT_EQ(e.failure_mode()[0], static_cast<std::int8_t>(ebpm::FailureMode::compression));
  EXPECT_NEAR(e.break_time()[0], t_b, 1.0 * e.time_step());
}

TEST(BondedPair, TorsionFailsInShearAtThePredictedTime) {
  // Twisted at relative spin Ω: twist φ(t) = (Ω/ω) sin ωt, ω = √(2 k_t / I); τ = k_t φ r_b / (2 I_b)
  // (Eq. 13) reaches S_S = 60 MPa at t_b.
  const Scene scene = free_scene();
  const double spin = 10000;
  Engine e = impact_engine(scene, pair(Vec3::Zero(), Vec3(spin, 0, 0)), still(2e-5));
  const auto k = e.bond_stiffness(0);
  const double w = std::sqrt(2 * k.torsional / inertia);
  const double arg = 60e6 * 2 * k.inertia / k.radius * w / (spin * k.torsional);
  ASSERT_LT(arg, 1.0);
  const double t_b = std::asin(arg) / w;
  e.run();
  EXPECT_EQ(e.failure_mode()[0], static_cast<std::int8_t>(ebpm::FailureMode::shear));
  EXPECT_NEAR(e.break_time()[0], t_b, 1.0 * e.time_step());
}

TEST(BondedPair, TransverseShearFailsInShearWhenShearIsWeak) {
  // A transverse pull bends and shears the beam; with S_S ≪ S_T it fails in shear, with the
  // paper's S_S = S_T the bending stress (6× the shear stress for L = 4 r_b) fails it in tension.
  for (auto [ss, mode] : {std::pair{"5e6", ebpm::FailureMode::shear}, std::pair{"60e6", ebpm::FailureMode::tension}}) {
    const Scene scene = free_scene({std::string("bond.shear_strength=") + ss});
    Engine e = impact_engine(scene, pair(Vec3(0, 10.0, 0), Vec3::Zero()), still(5e-5));
    e.run();
    EXPECT_EQ(e.failure_mode()[0], static_cast<std::int8_t>(mode)) << ss;
  }
}

TEST(BondedPair, RigidMotionsGiveNoLoad) {
  // A translating pair and a pair spinning about its own axis (uniform ω along x̂) stay unloaded.
  const Scene scene = free_scene();
  Assembly a = test::make_assembly({Vec3(0, 0, 0), Vec3(L, 0, 0)}, {r, r}, {{0, 1}});
  a.velocity = {Vec3(3, -2, 1), Vec3(3, -2, 1)};
  a.angular_velocity = {Vec3(500, 0, 0), Vec3(500, 0, 0)};
  a.has_velocities = true;
  Engine e = impact_engine(scene, a, still(1e-4));
  e.run();
  const double scale = e.bond_stiffness(0).axial * 1e-12;  // the load of a 1 pm stretch
  for (double f : e.bond_load(0)) EXPECT_LE(std::abs(f), scale);
}

TEST(TimeStep, PaperParametersGive606e8) {
  // Two of the smallest spheres (r_min = 1.15 mm) bonded with the paper's Table 2: the Rayleigh
  // bound of Eq. 16 governs and ξ = 0.05 gives 6.06e-8 s (docs/physics.md "Time step").
  const Scene scene = test::paper_scene();
  const double rm = 1.15e-3;
  const Assembly a = test::make_assembly({Vec3(0, 0, 0.01), Vec3(2 * rm, 0, 0.01)}, {rm, rm}, {{0, 1}});
  ImpactSetup s;
  s.velocity = 10;
  s.end_time = 1e-6;
  Engine e = impact_engine(scene, a, s);
  EXPECT_NEAR(e.time_step(), 6.06e-8, 0.005e-8);
  EXPECT_LT(e.time_step_bounds().rayleigh, e.time_step_bounds().bond);
  EXPECT_LT(e.time_step_bounds().rayleigh, e.time_step_bounds().rotational);
}
