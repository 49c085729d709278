#pragma once
// The solid the packer fills (docs/scene.md `assembly.shape`): an origin-centred sphere of radius R
// or a cylinder of diameter D and height H with its axis along z. The packer needs of it only what
// this interface gives: its volume, a cube that holds it (cell lists, Morton order), the soft-wall
// force on a sphere that pokes out (U_wall = ½ out², out the distance the sphere crosses the wall),
// a projection back inside and uniform random points inside.
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/rng.hpp"
#include "core/scene.hpp"
#include "core/vec.hpp"

namespace dembreak {

class Container {
 public:
  virtual ~Container() = default;
  /// Volume / (4/3 π): R³ for the sphere, ¾ (D/2)² H for the cylinder, so that the sphere's
  /// particle count and solid fraction are computed exactly as before the interface existed.
  virtual double reduced_volume() const = 0;
  /// Half-width of the origin-centred cube that holds the container.
  virtual double half_width() const = 0;
  /// True when a sphere of radius r at x lies wholly inside (closed).
  virtual bool inside(const Vec3& x, double r) const = 0;
  /// The largest distance by which a sphere of radius r at x crosses a wall (≤ 0 when inside);
  /// subtracts the harmonic wall force out·n (n the outward wall normal, unit stiffness) from f for
  /// every wall it crosses.
  virtual double wall_push(const Vec3& x, double r, Vec3& f) const = 0;
  /// x moved (along the wall normals) so that a sphere of radius r lies inside; x when it does.
  virtual Vec3 confine(const Vec3& x, double r) const = 0;
  /// Like confine, for the final positions in SI units: pulls a crossing sphere in by a further
  /// relative 1e-14 so that |x| + r ≤ R holds after rounding.
  virtual Vec3 clamp_inside(const Vec3& x, double r) const = 0;
  /// A uniform random point at which a sphere of radius r lies inside (rejection sampling).
  virtual Vec3 random_point(Rng& rng, double r) const = 0;
  /// The same shape with every length divided by `unit`.
  virtual std::unique_ptr<Container> in_units(double unit) const = 0;
};

class SphereContainer final : public Container {
 public:
  explicit SphereContainer(double radius) : R_(radius) {}
  double reduced_volume() const override { return std::pow(R_, 3); }
  double half_width() const override { return R_; }
  bool inside(const Vec3& x, double r) const override { return x.norm() + r <= R_; }
  double wall_push(const Vec3& x, double r, Vec3& f) const override;
  Vec3 confine(const Vec3& x, double r) const override;
  Vec3 clamp_inside(const Vec3& x, double r) const override;
  Vec3 random_point(Rng& rng, double r) const override;
  std::unique_ptr<Container> in_units(double unit) const override { return std::make_unique<SphereContainer>(R_ / unit); }
  double radius() const { return R_; }

 private:
  double R_;
};

/// Axis z, centre at the origin: x² + y² ≤ (D/2)², |z| ≤ H/2.
class CylinderContainer final : public Container {
 public:
  CylinderContainer(double diameter, double height) : R_(0.5 * diameter), h_(0.5 * height) {}
  double reduced_volume() const override { return 0.75 * R_ * R_ * 2 * h_; }
  double half_width() const override { return std::max(R_, h_); }
  bool inside(const Vec3& x, double r) const override;
  double wall_push(const Vec3& x, double r, Vec3& f) const override;
  Vec3 confine(const Vec3& x, double r) const override;
  Vec3 clamp_inside(const Vec3& x, double r) const override;
  Vec3 random_point(Rng& rng, double r) const override;
  std::unique_ptr<Container> in_units(double unit) const override {
    return std::make_unique<CylinderContainer>(2 * R_ / unit, 2 * h_ / unit);
  }

 private:
  double R_, h_;  // radius and half-height
};

/// The container of the scene's assembly (SI units).
std::unique_ptr<Container> make_container(const AssemblyParams& a);

}  // namespace dembreak
