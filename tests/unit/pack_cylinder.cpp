// pack in a cylinder (docs/scene.md assembly.shape "cylinder"): the container's geometry against
// hand-worked points, and a small packing checked as the sphere's is in pack_packing.cpp: N from
// the volume π D² H / 4, every sphere inside (brute force), the overlap aim by an O(N²) scan, the
// solid fraction from the drawn radii, the radii against uniform (Kolmogorov–Smirnov), and
// determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/errors.hpp"
#include "pack/container.hpp"
#include "pack/pack.hpp"
#include "support/pack_checks.hpp"

using namespace dembreak;

namespace {

/// A cylinder of diameter D and height H, the paper's radii.
AssemblyParams cylinder(double D, double H, double phi) {
  AssemblyParams a = test::uniform_assembly("cylinder", phi);
  a.diameter = D;
  a.height = H;
  return a;
}

// D 20 mm × H 40 mm at 0.585 (about 580 spheres; through the thermostatted compression).
const Packing& packed() {
  static const Packing p = pack_spheres(cylinder(0.020, 0.040, 0.585), 1);
  return p;
}

}  // namespace

TEST(CylinderContainer, WallDistanceForceAndConfine) {
  const CylinderContainer c(2.0, 4.0);  // R 1, half-height 2
  EXPECT_NEAR(c.reduced_volume() * 4.0 / 3.0 * std::numbers::pi, std::numbers::pi * 1 * 4, 1e-12);
  EXPECT_DOUBLE_EQ(c.half_width(), 2.0);
  Vec3 f = Vec3::Zero();
  // Inside: negative distance to the nearest wall, no force.
  EXPECT_NEAR(c.wall_push(Vec3(0.3, 0.4, 1.0), 0.1, f), std::max(0.5 + 0.1 - 1, 1.0 + 0.1 - 2), 1e-15);
  EXPECT_EQ(f, Vec3::Zero());
  EXPECT_TRUE(c.inside(Vec3(0.3, 0.4, 1.0), 0.1));
  // Through the side by 0.1 at (0.6, 0.8): the force is −0.1 along the radial normal (0.6, 0.8, 0).
  EXPECT_NEAR(c.wall_push(Vec3(0.6, 0.8, 0), 0.1, f), 0.1, 1e-15);
  EXPECT_NEAR((f - Vec3(-0.06, -0.08, 0)).norm(), 0, 1e-15);
  // Through the bottom end by 0.3 and the side by 0.3: both walls push; the larger crossing is returned.
  f.setZero();
  EXPECT_NEAR(c.wall_push(Vec3(0, 0.95, -1.95), 0.35, f), 0.3, 1e-15);
  EXPECT_NEAR((f - Vec3(0, -0.3, 0.3)).norm(), 0, 1e-15);
  EXPECT_FALSE(c.inside(Vec3(0, 0.95, -1.95), 0.35));
  const Vec3 y = c.confine(Vec3(3, 4, 5), 0.5);
  EXPECT_NEAR((y - Vec3(0.3, 0.4, 1.5)).norm(), 0, 1e-15);
  EXPECT_TRUE(c.inside(c.clamp_inside(Vec3(3, 4, -5), 0.5), 0.5));
  // Random points: inside, and uniform enough that the mean of z² is h'²/3 (h' = 2 − 0.5; 2 %,
  // 20 standard errors of the 4e4-point mean).
  Rng rng(9);
  double z2 = 0;
  for (int i = 0; i < 40000; ++i) {
    const Vec3 p = c.random_point(rng, 0.5);
    ASSERT_TRUE(c.inside(p, 0.5));
    z2 += p.z() * p.z() / 40000;
  }
  EXPECT_NEAR(z2, 1.5 * 1.5 / 3, 0.02 * 0.75);
}

TEST(PackCylinder, CountFromTheCylinderVolume) {
  // N · E[4/3 π r³] = φ π (D/2)² H, E[r³] = (b⁴ − a⁴) / (4 (b − a)).
  const auto a = cylinder(0.1, 0.2, 0.63);
  const double m3 = (std::pow(1.71e-3, 4) - std::pow(1.15e-3, 4)) / (4 * 0.56e-3);
  const double n = 0.63 * std::numbers::pi * 0.05 * 0.05 * 0.2 / (4.0 / 3.0 * std::numbers::pi * m3);
  EXPECT_EQ(particle_count(a), std::llround(n));
  EXPECT_NEAR(static_cast<double>(particle_count(a)), 77800, 100);  // the paper's cylinder: ≈ 77,800
}

TEST(PackCylinder, EverySphereInsideWithoutOverlap) {
  const auto& p = packed();
  for (std::size_t i = 0; i < p.radius.size(); ++i) {
    ASSERT_LE(std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i], 0.010) << i;
    ASSERT_LE(std::abs(p.position[i].z()) + p.radius[i], 0.020) << i;
  }
  const double worst = test::brute_max_overlap(p);
  EXPECT_LE(worst, 1e-4 * 1.15e-3);  // the packer's aim (the same bound as the sphere's)
  EXPECT_DOUBLE_EQ(p.stats.max_overlap, std::max(0.0, worst));
  // The packing fills the whole cylinder: spheres touch (within 2 r_max of) both end faces and the side.
  double z_lo = 1, z_hi = -1, rho = 0;
  for (std::size_t i = 0; i < p.radius.size(); ++i) {
    z_lo = std::min(z_lo, p.position[i].z() - p.radius[i]);
    z_hi = std::max(z_hi, p.position[i].z() + p.radius[i]);
    rho = std::max(rho, std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i]);
  }
  EXPECT_LT(z_lo, -0.020 + 2 * 1.71e-3);
  EXPECT_GT(z_hi, 0.020 - 2 * 1.71e-3);
  EXPECT_GT(rho, 0.010 - 2 * 1.71e-3);
}

TEST(PackCylinder, SolidFractionAndRadii) {
  const auto& p = packed();
  double v = 0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double phi = v / (std::numbers::pi * 0.010 * 0.010 * 0.040);
  EXPECT_NEAR(p.stats.solid_fraction, phi, 1e-12);
  // φ scatters about the target with σ = φ CV(r³)/√N, CV(r³) = 0.33: 4σ.
  EXPECT_NEAR(phi, 0.585, 4 * 0.585 * 0.33 / std::sqrt(static_cast<double>(p.radius.size())));
  // KS at the 1 % level.
  EXPECT_LT(test::ks_uniform(p.radius, 1.15e-3, 1.71e-3), test::ks_critical(p.radius.size(), 0.01));
}

TEST(PackCylinder, DeterministicForASeed) {
  const Packing again = pack_spheres(cylinder(0.020, 0.040, 0.585), 1);
  const auto& p = packed();
  ASSERT_EQ(again.position.size(), p.position.size());
  EXPECT_EQ(std::memcmp(again.position.data(), p.position.data(), p.position.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(again.radius.data(), p.radius.data(), p.radius.size() * sizeof(double)), 0);
}

TEST(PackCylinder, TooSmallForAParticleNamesTheKey) {
  for (auto [a, key] : {std::pair{cylinder(0.003, 0.02, 0.5), "assembly.diameter"}, std::pair{cylinder(0.02, 0.003, 0.5), "assembly.height"}}) {
    try {
      pack_spheres(a, 1, {}, "c.json");
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("c.json: ") + key + ": the cylinder must hold at least one particle"),
                std::string::npos)
          << e.what();
    }
  }
}
