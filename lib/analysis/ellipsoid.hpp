#pragma once
// The equivalent ellipsoid of a fragment (docs/physics.md, "Analysis") and its sieve sizes D1, D2 (paper Eq. 18).
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "core/vec.hpp"

namespace dembreak {

struct Ellipsoid {
  Vec3 center = Vec3::Zero();
  Vec3 semi_axes = Vec3::Zero();  // a ≥ b ≥ c
  Mat3 axes = Mat3::Identity();   // column k: unit direction of semi_axes[k]
};

/// Values of /sizes/method (docs/file-formats.md).
enum class FitMethod : std::uint8_t { moments = 0, surface = 1 };
/// Why a fragment asked for `surface` got `moments` (/sizes/fallback, docs/file-formats.md).
enum class Fallback : std::uint8_t {
  none = 0,
  too_few_particles = 1,  // fewer than surface_min_particles members
  not_an_ellipsoid = 2,   // the fitted quadric is not a real ellipsoid (or not finite)
  implausible = 3,        // an ellipsoid, but its centre or size is far outside the cluster
};
std::string to_string(Fallback why);
FitMethod parse_fit_method(const std::string& name, const std::string& origin);

/// Below this many particles the surface fit falls back to moments (docs/physics.md, "Analysis").
inline constexpr std::size_t surface_min_particles = 10;
/// Number of directions of the support points of the surface fit.
inline constexpr std::size_t surface_directions = 400;

/// Mass-moment (inertia-equivalent) ellipsoid: semi-axes √(5 λ_i), λ_i the eigenvalues of the
/// mass covariance of the member spheres including each sphere's own r²/5 (a uniform solid
/// ellipsoid of semi-axes a_i has covariance a_i²/5). Exact for one sphere; defined for any
/// non-empty cluster.
Ellipsoid moment_ellipsoid(const Vec3Array& position, std::span<const double> radius, std::span<const double> mass,
                           std::span<const std::int64_t> members);

/// `k` unit directions spread evenly over the sphere (Fibonacci lattice).
Vec3Array fibonacci_directions(std::size_t k);

/// Points on the convex hull of the union of the member spheres: for each direction n, the support
/// point c_j + r_j n of the sphere j maximising c_j·n + r_j. These are the convex-hull vertices of
/// points sampled at the same directions on every member sphere's surface.
Vec3Array hull_support_points(const Vec3Array& position, std::span<const double> radius,
                              std::span<const std::int64_t> members, const Vec3Array& directions);

/// Algebraic least-squares quadric A x² + B y² + C z² + 2D xy + 2E xz + 2F yz + 2G x + 2H y + 2I z = 1
/// through `points` (Petrov's MATLAB ellipsoid_fit, the paper's tool), in centred and scaled
/// coordinates; nullopt when the quadric is not a real ellipsoid.
std::optional<Ellipsoid> fit_quadric_ellipsoid(const Vec3Array& points);

struct FragmentFit {
  Ellipsoid ellipsoid;
  FitMethod method = FitMethod::moments;  // the method used
  Fallback fallback = Fallback::none;     // why `surface` was not used, when it was asked for
};

/// The fragment's ellipsoid by `requested`, falling back from surface to moments as docs/physics.md says.
FragmentFit fit_fragment(const Vec3Array& position, std::span<const double> radius, std::span<const double> mass,
                         std::span<const std::int64_t> members, FitMethod requested);

/// Eq. 18 with b_d = 2b, c_d = 2c: D1 = √(0.5 (b_d² + c_d²)).
double size_d1(const Vec3& semi_axes);
/// Eq. 18: D2 = b_d √(0.5 (1 + α²)).
double size_d2(const Vec3& semi_axes, double alpha);

}  // namespace dembreak
