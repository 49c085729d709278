#include "analysis/ellipsoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "core/errors.hpp"

namespace dembreak {
namespace {

/// Eigen-decomposition of a symmetric 3×3 matrix sorted by decreasing eigenvalue.
std::pair<Vec3, Mat3> sorted_eigen(const Mat3& m) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(m);
  Vec3 values;
  Mat3 vectors;
  for (int k = 0; k < 3; ++k) {  // Eigen returns ascending eigenvalues
    values[k] = es.eigenvalues()[2 - k];
    vectors.col(k) = es.eigenvectors().col(2 - k);
  }
  return {values, vectors};
}

std::size_t index(std::int64_t i) { return static_cast<std::size_t>(i); }

}  // namespace

std::string to_string(Fallback why) {
  switch (why) {
    case Fallback::none: return "none";
    case Fallback::too_few_particles: return "fewer than " + std::to_string(surface_min_particles) + " particles";
    case Fallback::not_an_ellipsoid: return "quadric not an ellipsoid";
    case Fallback::implausible: return "ellipsoid far outside the cluster";
  }
  return "unknown";
}

FitMethod parse_fit_method(const std::string& name, const std::string& origin) {
  if (name == "moments") return FitMethod::moments;
  if (name == "surface") return FitMethod::surface;
  throw InputError(origin + ": must be moments or surface, got " + name);
}

Ellipsoid moment_ellipsoid(const Vec3Array& position, std::span<const double> radius, std::span<const double> mass,
                           std::span<const std::int64_t> members) {
  if (members.empty()) throw InputError("moment ellipsoid: empty cluster");
  double total = 0;
  Vec3 center = Vec3::Zero();
  for (auto i : members) {
    total += mass[index(i)];
    center += mass[index(i)] * position[index(i)];
  }
  center /= total;
  // Two passes (about the centre of mass) so that far-off coordinates cost no precision.
  Mat3 cov = Mat3::Zero();
  for (auto i : members) {
    const Vec3 d = position[index(i)] - center;
    const double r = radius[index(i)];
    cov += mass[index(i)] * (d * d.transpose() + (r * r / 5.0) * Mat3::Identity());
  }
  cov /= total;
  const auto [lambda, vectors] = sorted_eigen(cov);
  Ellipsoid e;
  e.center = center;
  e.axes = vectors;
  for (int k = 0; k < 3; ++k) e.semi_axes[k] = std::sqrt(5.0 * std::max(lambda[k], 0.0));
  return e;
}

Vec3Array fibonacci_directions(std::size_t k) {
  Vec3Array out(k);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < k; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(k);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    out[i] = Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return out;
}

Vec3Array hull_support_points(const Vec3Array& position, std::span<const double> radius,
                              std::span<const std::int64_t> members, const Vec3Array& directions) {
  Vec3Array points(directions.size());
  for (std::size_t d = 0; d < directions.size(); ++d) {
    const Vec3& n = directions[d];
    double best = -std::numeric_limits<double>::infinity();
    std::size_t arg = index(members.front());
    for (auto i : members) {
      const double h = position[index(i)].dot(n) + radius[index(i)];  // support function of sphere i
      if (h > best) {
        best = h;
        arg = index(i);
      }
    }
    points[d] = position[arg] + radius[arg] * n;
  }
  return points;
}

std::optional<Ellipsoid> fit_quadric_ellipsoid(const Vec3Array& points) {
  if (points.size() < 9) return std::nullopt;
  // Centre and scale for conditioning; the origin must lie inside for the "= 1" normalisation.
  Vec3 c0 = Vec3::Zero();
  for (const auto& p : points) c0 += p;
  c0 /= static_cast<double>(points.size());
  double scale = 0;
  for (const auto& p : points) scale += (p - c0).squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(points.size()));
  if (!(scale > 0) || !std::isfinite(scale)) return std::nullopt;

  Eigen::MatrixXd d(static_cast<Eigen::Index>(points.size()), 9);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 p = (points[i] - c0) / scale;
    const auto r = static_cast<Eigen::Index>(i);
    d.row(r) << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2 * p.x() * p.y(), 2 * p.x() * p.z(),
        2 * p.y() * p.z(), 2 * p.x(), 2 * p.y(), 2 * p.z();
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(d.rows());
  const Eigen::VectorXd v = d.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(ones);
  if (!v.allFinite()) return std::nullopt;

  Mat3 a3;
  a3 << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  const Vec3 g(v[6], v[7], v[8]);
  // Centre x0 solves A x0 = −g; then (x−x0)ᵀ A (x−x0) = 1 + x0ᵀ A x0.
  const Eigen::FullPivLU<Mat3> lu(a3);
  if (!lu.isInvertible()) return std::nullopt;
  const Vec3 x0 = -lu.solve(g);
  const double rhs = 1.0 + x0.dot(a3 * x0);
  if (!(rhs > 0) || !std::isfinite(rhs)) return std::nullopt;
  const auto [lambda, vectors] = sorted_eigen(a3 / rhs);
  if (!(lambda[2] > 0) || !lambda.allFinite()) return std::nullopt;

  Ellipsoid e;
  e.center = c0 + scale * x0;
  // The smallest eigenvalue of the form is the longest semi-axis: reverse to a ≥ b ≥ c.
  for (int k = 0; k < 3; ++k) {
    e.semi_axes[k] = scale / std::sqrt(lambda[2 - k]);
    e.axes.col(k) = vectors.col(2 - k);
  }
  if (!e.semi_axes.allFinite() || !e.center.allFinite()) return std::nullopt;
  return e;
}

FragmentFit fit_fragment(const Vec3Array& position, std::span<const double> radius, std::span<const double> mass,
                         std::span<const std::int64_t> members, FitMethod requested) {
  FragmentFit fit;
  fit.ellipsoid = moment_ellipsoid(position, radius, mass, members);
  if (requested == FitMethod::moments) return fit;
  if (members.size() < surface_min_particles) {
    fit.fallback = Fallback::too_few_particles;
    return fit;
  }
  static const Vec3Array directions = fibonacci_directions(surface_directions);
  const auto surface = fit_quadric_ellipsoid(hull_support_points(position, radius, members, directions));
  if (!surface) {
    fit.fallback = Fallback::not_an_ellipsoid;
    return fit;
  }
  // The cluster's bounding radius about its centre of mass: a sound fit lies within a few of it.
  double bound = 0;
  for (auto i : members)
    bound = std::max(bound, (position[index(i)] - fit.ellipsoid.center).norm() + radius[index(i)]);
  if ((surface->center - fit.ellipsoid.center).norm() > bound || surface->semi_axes[0] > 2.0 * bound) {
    fit.fallback = Fallback::implausible;
    return fit;
  }
  fit.ellipsoid = *surface;
  fit.method = FitMethod::surface;
  return fit;
}

double size_d1(const Vec3& semi_axes) {
  const double bd = 2 * semi_axes[1], cd = 2 * semi_axes[2];
  return std::sqrt(0.5 * (bd * bd + cd * cd));  // Eq. 18
}

double size_d2(const Vec3& semi_axes, double alpha) {
  return 2 * semi_axes[1] * std::sqrt(0.5 * (1 + alpha * alpha));  // Eq. 18
}

}  // namespace dembreak
