// Equivalent ellipsoids (docs/physics.md, "Analysis") against analytic covariances, a packed ellipsoid of known axes,
// exact quadric recovery, rotations and degenerate clusters; sizes of Eq. 18.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "analysis/ellipsoid.hpp"
#include "core/rng.hpp"

using namespace dembreak;

namespace {

struct Cluster {
  Vec3Array position;
  std::vector<double> radius, mass;
  std::vector<std::int64_t> members;
  void add(const Vec3& x, double r) {
    members.push_back(static_cast<std::int64_t>(position.size()));
    position.push_back(x);
    radius.push_back(r);
    mass.push_back(r * r * r);  // ∝ volume, one density
  }
  Ellipsoid moments() const { return moment_ellipsoid(position, radius, mass, members); }
  FragmentFit fit(FitMethod m) const { return fit_fragment(position, radius, mass, members, m); }
};

Mat3 random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

/// FCC packing of spheres of radius r (touching neighbours) whose centres lie inside the ellipsoid
/// of semi-axes `axes` (along x, y, z), the lattice randomly rotated and shifted.
Cluster packed_ellipsoid(const Vec3& axes, double r, Rng& rng) {
  const double cell = 2 * std::numbers::sqrt2 * r;
  const Mat3 rot = random_rotation(rng);
  const Vec3 shift(rng.uniform(), rng.uniform(), rng.uniform());
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  const int span = static_cast<int>(axes.maxCoeff() / cell) + 2;
  Cluster c;
  for (int i = -span; i <= span; ++i)
    for (int j = -span; j <= span; ++j)
      for (int k = -span; k <= span; ++k)
        for (const auto& b : basis) {
          const Vec3 x = rot * (cell * (Vec3(i, j, k) + b + shift));
          if (x.cwiseQuotient(axes).squaredNorm() <= 1.0) c.add(x, r);
        }
  return c;
}

}  // namespace

TEST(AnalysisEllipsoid, OneSphereIsExact) {
  Cluster c;
  c.add(Vec3(0.3, -0.2, 7.0), 1.5e-3);
  const auto e = c.moments();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.semi_axes[k], 1.5e-3, 1e-15);
  EXPECT_TRUE(e.center.isApprox(Vec3(0.3, -0.2, 7.0)));
  const auto s = c.fit(FitMethod::surface);  // one sphere: too few for the surface fit
  EXPECT_EQ(s.method, FitMethod::moments);
  EXPECT_EQ(s.fallback, Fallback::too_few_particles);
  EXPECT_NEAR(s.ellipsoid.semi_axes[2], 1.5e-3, 1e-15);
}

TEST(AnalysisEllipsoid, TwoTouchingSpheresAnalyticCovariance) {
  // Centres at ±r on x: var_x = r² + r²/5, var_y = var_z = r²/5 → a = √6 r, b = c = r.
  const double r = 2e-3;
  Cluster c;
  c.add(Vec3(-r, 0, 0), r);
  c.add(Vec3(r, 0, 0), r);
  const auto e = c.moments();
  EXPECT_NEAR(e.semi_axes[0], std::sqrt(6.0) * r, 1e-15);
  EXPECT_NEAR(e.semi_axes[1], r, 1e-15);
  EXPECT_NEAR(e.semi_axes[2], r, 1e-15);
  EXPECT_NEAR(std::abs(e.axes.col(0).x()), 1.0, 1e-12);
}

TEST(AnalysisEllipsoid, Lattice5x3x1) {
  // Spacing 2r: var_x = 8 r², var_y = 8/3 r², var_z = 0, each plus r²/5.
  const double r = 1e-3;
  Cluster c;
  for (int i = -2; i <= 2; ++i)
    for (int j = -1; j <= 1; ++j) c.add(Vec3(2 * r * i, 2 * r * j, 0), r);
  const auto e = c.moments();
  EXPECT_NEAR(e.semi_axes[0], std::sqrt(41.0) * r, 1e-14);
  EXPECT_NEAR(e.semi_axes[1], std::sqrt(43.0 / 3.0) * r, 1e-14);
  EXPECT_NEAR(e.semi_axes[2], r, 1e-14);
}

TEST(AnalysisEllipsoid, PackedEllipsoidOfKnownAxesWithin3Percent) {
  // Spheres with centres filling E(A) carry a uniform mass density in E(A) up to the lattice
  // granularity, so the moment axes are A (error O(r/A) ≈ 1–2 %); the hull of the spheres is E(A)
  // dilated by r, whose principal axes are A + r.
  Rng rng(7);
  const double r = 1e-3;
  const Vec3 axes(20e-3, 12e-3, 8e-3);
  for (int trial = 0; trial < 3; ++trial) {
    const auto c = packed_ellipsoid(axes, r, rng);
    ASSERT_GT(c.members.size(), 1000u);
    const auto e = c.moments();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.semi_axes[k] / axes[k], 1.0, 0.03) << "axis " << k;
    const auto s = c.fit(FitMethod::surface);
    ASSERT_EQ(s.method, FitMethod::surface);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.ellipsoid.semi_axes[k] / (axes[k] + r), 1.0, 0.03) << "axis " << k;
  }
}

TEST(AnalysisEllipsoid, QuadricFitRecoversAnExactEllipsoid) {
  Rng rng(11);
  const Mat3 rot = random_rotation(rng);
  const Vec3 axes(3.0, 2.0, 0.5), center(10, -4, 2);
  Vec3Array points;
  for (const auto& n : fibonacci_directions(200)) points.push_back(center + rot * axes.cwiseProduct(n));
  const auto e = fit_quadric_ellipsoid(points);
  ASSERT_TRUE(e.has_value());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e->semi_axes[k], axes[k], 1e-9);
  EXPECT_LT((e->center - center).norm(), 1e-9);
  EXPECT_NEAR(std::abs(e->axes.col(0).dot(rot.col(0))), 1.0, 1e-9);
  // A hyperboloid x² + y² − z² = 1 is not an ellipsoid.
  Vec3Array hyper;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 5; ++j) {
      const double t = 2 * std::numbers::pi * i / 20, z = -1.0 + 0.5 * j, rho = std::sqrt(1 + z * z);
      hyper.emplace_back(rho * std::cos(t), rho * std::sin(t), z);
    }
  EXPECT_FALSE(fit_quadric_ellipsoid(hyper).has_value());
}

TEST(AnalysisEllipsoid, RotationInvariance) {
  Rng rng(3);
  const auto base = packed_ellipsoid(Vec3(12e-3, 8e-3, 5e-3), 1e-3, rng);
  const auto e0 = base.moments();
  const auto s0 = base.fit(FitMethod::surface);
  ASSERT_EQ(s0.method, FitMethod::surface);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat3 rot = random_rotation(rng);
    const Vec3 shift(rng.normal(), rng.normal(), rng.normal());
    Cluster c = base;
    for (auto& x : c.position) x = rot * x + shift;
    const auto e = c.moments();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.semi_axes[k], e0.semi_axes[k], 1e-12 * e0.semi_axes[0]);
    EXPECT_NEAR(std::abs(e.axes.col(0).dot(rot * e0.axes.col(0))), 1.0, 1e-9);
    // The surface fit samples fixed directions, so it is invariant only to the sampling: 1 %.
    const auto s = c.fit(FitMethod::surface);
    ASSERT_EQ(s.method, FitMethod::surface);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.ellipsoid.semi_axes[k] / s0.ellipsoid.semi_axes[k], 1.0, 0.01);
  }
}

TEST(AnalysisEllipsoid, DegenerateClustersHaveNoNaN) {
  const double r = 1e-3;
  Cluster line, sheet;
  for (int i = 0; i < 12; ++i) line.add(Vec3(2 * r * i, 0, 0), r);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) sheet.add(Vec3(2 * r * i, 2 * r * j, 0), r);
  for (const auto* c : {&line, &sheet})
    for (auto m : {FitMethod::moments, FitMethod::surface}) {
      const auto f = c->fit(m);
      EXPECT_TRUE(f.ellipsoid.semi_axes.allFinite());
      EXPECT_TRUE(f.ellipsoid.center.allFinite());
      EXPECT_GE(f.ellipsoid.semi_axes[0], f.ellipsoid.semi_axes[1]);
      EXPECT_GE(f.ellipsoid.semi_axes[1], f.ellipsoid.semi_axes[2]);
      EXPECT_GT(f.ellipsoid.semi_axes[2], 0.0);
      EXPECT_TRUE(std::isfinite(size_d2(f.ellipsoid.semi_axes, 0.9)));
    }
  // Moments of a line: var_x = (n² − 1)/3 r² for n spheres at spacing 2r; across it only r²/5.
  const auto e = line.moments();
  EXPECT_NEAR(e.semi_axes[0], std::sqrt(5.0 * (143.0 / 3.0 + 0.2)) * r, 1e-14);
  EXPECT_NEAR(e.semi_axes[1], r, 1e-14);
  EXPECT_NEAR(e.semi_axes[2], r, 1e-14);
  EXPECT_NEAR(sheet.moments().semi_axes[2], r, 1e-14);
}

TEST(AnalysisEllipsoid, SizesEq18) {
  const Vec3 axes(3.0, 2.0, 1.0);  // b_d = 4, c_d = 2
  EXPECT_DOUBLE_EQ(size_d1(axes), std::sqrt(0.5 * (16.0 + 4.0)));
  EXPECT_DOUBLE_EQ(size_d2(axes, 0.9), 4.0 * std::sqrt(0.5 * 1.81));
  EXPECT_DOUBLE_EQ(size_d2(Vec3(1, 1, 1), 1.0), 2.0);  // a sphere with α = 1: its diameter
}
