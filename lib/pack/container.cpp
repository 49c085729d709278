#include "pack/container.hpp"

#include <algorithm>
#include <cmath>

namespace dembreak {

double SphereContainer::wall_push(const Vec3& x, double r, Vec3& f) const {
  const double rho = x.norm();
  const double out = rho + r - R_;
  if (out > 0 && rho > 0) f -= x * (out / rho);
  return out;
}

Vec3 SphereContainer::confine(const Vec3& x, double r) const {
  const double rho = x.norm();
  const double limit = std::max(0.0, R_ - r);
  return rho > limit ? Vec3(x * (limit / rho)) : x;
}

Vec3 SphereContainer::clamp_inside(const Vec3& x, double r) const {
  const double rho = x.norm();
  return rho + r > R_ ? Vec3(x * (std::max(0.0, R_ - r) / rho * (1 - 1e-14))) : x;
}

Vec3 SphereContainer::random_point(Rng& rng, double r) const {
  // Uniform in the ball of radius max(0, R − r) by rejection from the cube (52 % acceptance).
  const double rho = std::max(0.0, R_ - r);
  for (;;) {
    const Vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (p.squaredNorm() <= 1) return rho * p;
  }
}

bool CylinderContainer::inside(const Vec3& x, double r) const {
  return std::hypot(x.x(), x.y()) + r <= R_ && std::abs(x.z()) + r <= h_;
}

double CylinderContainer::wall_push(const Vec3& x, double r, Vec3& f) const {
  const double rho = std::hypot(x.x(), x.y());
  const double out_side = rho + r - R_;
  if (out_side > 0 && rho > 0) {
    f.x() -= x.x() * (out_side / rho);
    f.y() -= x.y() * (out_side / rho);
  }
  const double out_end = std::abs(x.z()) + r - h_;
  if (out_end > 0) f.z() -= std::copysign(out_end, x.z());
  return std::max(out_side, out_end);
}

Vec3 CylinderContainer::confine(const Vec3& x, double r) const {
  Vec3 y = x;
  const double rho = std::hypot(x.x(), x.y());
  const double limit = std::max(0.0, R_ - r);
  if (rho > limit) {
    y.x() *= limit / rho;
    y.y() *= limit / rho;
  }
  const double zl = std::max(0.0, h_ - r);
  y.z() = std::clamp(x.z(), -zl, zl);
  return y;
}

Vec3 CylinderContainer::clamp_inside(const Vec3& x, double r) const {
  Vec3 y = x;
  const double rho = std::hypot(x.x(), x.y());
  if (rho + r > R_) {
    const double s = std::max(0.0, R_ - r) / rho * (1 - 1e-14);
    y.x() *= s;
    y.y() *= s;
  }
  if (std::abs(x.z()) + r > h_) y.z() = std::copysign(std::max(0.0, h_ - r) * (1 - 1e-14), x.z());
  return y;
}

Vec3 CylinderContainer::random_point(Rng& rng, double r) const {
  // Uniform in the disc of radius max(0, R − r) by rejection from the square (79 % acceptance),
  // then uniform in |z| ≤ max(0, h − r).
  const double rho = std::max(0.0, R_ - r), zl = std::max(0.0, h_ - r);
  for (;;) {
    const double u = rng.uniform(-1, 1), v = rng.uniform(-1, 1);
    if (u * u + v * v <= 1) return Vec3(rho * u, rho * v, rng.uniform(-zl, zl));
  }
}

std::unique_ptr<Container> make_container(const AssemblyParams& a) {
  if (a.shape == "cylinder") return std::make_unique<CylinderContainer>(a.diameter, a.height);
  return std::make_unique<SphereContainer>(a.radius);
}

}  // namespace dembreak
