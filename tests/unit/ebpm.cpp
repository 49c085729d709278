// The EBPM bond law (lib/physics/ebpm): K of Eq. 6 against Timoshenko beam theory, the strain
// energy closed form against ½ uᵀKu, the stresses of Eqs 9–13, and the frame update.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "physics/ebpm.hpp"

using namespace dembreak;
using namespace dembreak::ebpm;

namespace {
// Paper Table 2 bond between two spheres of r = 1.43 mm (the mean radius), λ = 0.5.
const double E = 28e9, nu = 0.2, r = 1.43e-3, rb = 0.5 * r, L = 2 * r, fs = 10.0 / 9.0;
Stiffness paper_bond() { return make_stiffness(E, nu, rb, L, fs); }

Eigen::Matrix<double, 12, 12> K_of(const Stiffness& k) {
  const auto flat = stiffness_matrix(k);
  Eigen::Matrix<double, 12, 12> K;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) K(i, j) = flat[static_cast<std::size_t>(12 * i + j)];
  return K;
}

Eigen::Matrix<double, 12, 1> rigid_mode(const Vec3& translation, const Vec3& rotation) {
  // Rigid motion of the beam x ∈ [0, L] along x̂: u(x) = t + ω × (x x̂), θ = ω.
  Eigen::Matrix<double, 12, 1> u;
  const Vec3 ua = translation, ub = translation + rotation.cross(Vec3(L, 0, 0));
  u << ua, rotation, ub, rotation;
  return u;
}
}  // namespace

TEST(EbpmStiffness, SymmetricRankSixRigidModesInNullSpace) {
  const auto K = K_of(paper_bond());
  EXPECT_LE((K - K.transpose()).norm(), 1e-12 * K.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(K);
  const auto& lambda = eig.eigenvalues();
  const double largest = lambda.maxCoeff();
  int zeros = 0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_GE(lambda[i], -1e-12 * largest);  // positive semi-definite
    if (std::abs(lambda[i]) < 1e-12 * largest) ++zeros;
  }
  EXPECT_EQ(zeros, 6);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LE((K * rigid_mode(Vec3::Unit(axis), Vec3::Zero())).norm(), 1e-9 * largest * 1e-3);
    EXPECT_LE((K * rigid_mode(Vec3::Zero(), Vec3::Unit(axis) * 1e-3)).norm(), 1e-9 * largest * 1e-3);
  }
}

TEST(EbpmStiffness, AxialTorsionalAndBendingAgainstBeamTheory) {
  const Stiffness k = paper_bond();
  const double A = std::numbers::pi * rb * rb, I = std::numbers::pi * std::pow(rb, 4) / 4;
  const double G = E / (2 * (1 + nu));
  const auto K = K_of(k);
  // Axial: F = E A / L · Δ; torsion: M = G J / L · θ with J = 2I.
  EXPECT_NEAR(K(6, 6), E * A / L, 1e-12 * E * A / L);
  EXPECT_NEAR(K(9, 9), G * 2 * I / L, 1e-12 * G * 2 * I / L);
  // Cantilever clamped at A, tip load P at B: Timoshenko deflection P L³/(3EI) + P L/(κ G A)
  // (κ = 1/f_s) and rotation P L²/(2EI), in both bending planes.
  for (auto [u, t] : {std::pair{7, 11}, std::pair{8, 10}}) {
    Eigen::Matrix2d Kbb;
    Kbb << K(u, u), K(u, t), K(t, u), K(t, t);
    const Eigen::Vector2d d = Kbb.inverse() * Eigen::Vector2d(1.0, 0.0);  // unit tip force, no tip moment
    const double deflection = L * L * L / (3 * E * I) + L * fs / (G * A);
    EXPECT_NEAR(d[0], deflection, 1e-9 * deflection);
    EXPECT_NEAR(std::abs(d[1]), L * L / (2 * E * I), 1e-9 * L * L / (2 * E * I));
  }
  // φ = 12 f_s E I / (G A L²) (Eq. 6), 0.5 for the paper's bond with λ = 0.5, L = 2r.
  EXPECT_NEAR(k.phi, 12 * fs * E * I / (G * A * L * L), 1e-12);
  EXPECT_NEAR(k.phi, 0.5, 1e-12);
}

TEST(EbpmStiffness, EndMomentsBalanceTheEndShear) {
  // M_α + M_β + L x̂ × F_β = 0 for every deformation (docs/physics.md: no extra r × F moment).
  const Stiffness k = paper_bond();
  Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    Dof12 u;
    for (auto& x : u) x = 1e-6 * rng.normal();
    const Dof12 F = load_increment(k, u);
    const Vec3 Fb(F[B_F], F[B_F + 1], F[B_F + 2]);
    const Vec3 sum = Vec3(F[A_M], F[A_M + 1], F[A_M + 2]) + Vec3(F[B_M], F[B_M + 1], F[B_M + 2]) +
                     Vec3(L, 0, 0).cross(Fb);
    const Vec3 force_sum = Vec3(F[A_F], F[A_F + 1], F[A_F + 2]) + Fb;
    EXPECT_LE(sum.norm(), 1e-9 * L * Fb.norm() + 1e-30);
    EXPECT_LE(force_sum.norm(), 1e-9 * Fb.norm() + 1e-30);
  }
}

TEST(EbpmEnergy, ClosedFormEqualsHalfUKU) {
  const Stiffness k = paper_bond();
  const auto K = K_of(k);
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 12, 1> u;
    for (int i = 0; i < 12; ++i) u[i] = 1e-6 * rng.normal();
    const Eigen::Matrix<double, 12, 1> f = K * u;
    Dof12 F;
    for (int i = 0; i < 12; ++i) F[static_cast<std::size_t>(i)] = f[i];
    const double reference = 0.5 * u.dot(f);
    EXPECT_NEAR(strain_energy(k, F), reference, 1e-9 * reference);
  }
}

TEST(EbpmStresses, EquationsNineToThirteen) {
  const Stiffness k = paper_bond();
  const double A = k.area, I = k.inertia;
  Dof12 F{};
  F[B_F] = 100;   // tension F_βx
  F[A_F] = -100;
  F[A_M + 1] = 0.03;  // bending at A
  F[B_M + 2] = 0.04;  // bending at B (larger)
  F[A_M] = 0.02;      // torsion
  F[A_F + 1] = 30;    // shear at A
  F[A_F + 2] = -40;
  const Stresses s = stresses(k, F);
  EXPECT_NEAR(s.tension, 100 / A + rb * 0.04 / I, 1e-9 * s.tension);
  EXPECT_NEAR(s.compression, rb * 0.04 / I - 100 / A, 1e-9 * s.tension);
  EXPECT_NEAR(s.shear, 0.02 * rb / (2 * I) + 4 * 50 / (3 * A), 1e-9 * s.shear);
  // Failure modes: the largest stress/strength ratio above 1 wins.
  Strengths st{s.tension * 1.01, s.compression * 10, s.shear * 10};
  EXPECT_EQ(failure(s, st), FailureMode::intact);
  st.tensile = s.tension * 0.99;
  EXPECT_EQ(failure(s, st), FailureMode::tension);
  st.shear = s.shear * 0.5;
  double ratio = 0;
  EXPECT_EQ(failure(s, st, &ratio), FailureMode::shear);
  EXPECT_NEAR(ratio, 2.0, 1e-12);
  Dof12 C{};
  C[B_F] = -1000;
  C[A_F] = 1000;
  EXPECT_EQ(failure(stresses(k, C), Strengths{1, 1000 / A * 0.9, 1}), FailureMode::compression);
  // The other tensile-stress conventions (bond.tensile_stress) change σ_T only.
  const Stresses minus = stresses(k, F, -1.0), half = stresses(k, F, 0.5);
  EXPECT_NEAR(minus.tension, 100 / A - rb * 0.04 / I, 1e-9 * s.tension);
  EXPECT_NEAR(half.tension, 100 / A + rb * 0.04 / (2 * I), 1e-9 * s.tension);
  for (const Stresses& o : {minus, half}) {
    EXPECT_EQ(o.compression, s.compression);
    EXPECT_EQ(o.shear, s.shear);
  }
  EXPECT_EQ(stresses(k, F, 1.0).tension, s.tension);  // c = 1 is Eq. 11 bit for bit
}

TEST(EbpmFrame, CarryIsARotationAndRigidRotationGivesNoLoad) {
  // A bonded pair rotated rigidly about a fixed axis, step by step with Δθ = ω Δt for both ends
  // and Δd = the exact chord of each centre: the loads stay at rounding level.
  const Stiffness k = paper_bond();
  const Vec3 omega = Vec3(0.3, -1.0, 0.5).normalized() * 2e3;  // rad/s
  const double dt = 5e-8;
  const Eigen::AngleAxisd step_rotation(omega.norm() * dt, omega.normalized());
  Vec3 xa(0.1, 0.2, 0.3), xb = xa + L * Vec3(1, 1, 0).normalized();
  const Vec3 centre = 0.5 * (xa + xb);
  Frame frame = initial_frame((xb - xa).normalized());
  Dof12 F{};
  const int steps = 20000;  // 2 rad in all
  for (int s = 0; s < steps; ++s) {
    const Vec3 na = centre + step_rotation * (xa - centre), nb = centre + step_rotation * (xb - centre);
    advance(k, frame, F, (nb - na).normalized(), na - xa, nb - xb, omega * dt, omega * dt);
    xa = na;
    xb = nb;
    EXPECT_NEAR(frame.x.norm(), 1.0, 1e-12);
    EXPECT_NEAR(frame.y.dot(frame.x), 0.0, 1e-12);
  }
  // Compare with the load of a unit-scale deformation: a 1 nm stretch.
  const double scale = k.axial * 1e-9;
  for (double f : F) EXPECT_LE(std::abs(f), 1e-3 * scale);
  // Translation: exactly zero.
  Dof12 G{};
  Frame f2 = initial_frame(Vec3(0, 0, 1));
  for (int s = 0; s < 1000; ++s) advance(k, f2, G, Vec3(0, 0, 1), Vec3(1e-6, 2e-6, 3e-6), Vec3(1e-6, 2e-6, 3e-6), Vec3::Zero(), Vec3::Zero());
  for (double f : G) EXPECT_EQ(f, 0.0);
}
