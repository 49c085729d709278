#include "physics/hertz_mindlin.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dembreak::hm {

double damping_ratio(double e) {
  if (e <= 0) return -1.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

double effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
}

double effective_shear_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / E1 + 2 * (2 - nu2) * (1 + nu2) / E2);
}

double damping_coefficient(const Pair& p, double stiffness) {
  return -2 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(stiffness * p.m_star);
}

Normal normal_force(const Pair& p, double overlap, double normal_velocity) {
  Normal n;
  const double root = std::sqrt(p.R_star * overlap);
  n.elastic = 4.0 / 3.0 * p.E_star * root * overlap;
  n.stiffness = 2 * p.E_star * root;
  n.damping = -damping_coefficient(p, n.stiffness) * normal_velocity;
  n.total = n.elastic + n.damping;
  if (p.clip_normal_force && n.total < 0) n.total = 0;
  return n;
}

double normal_energy(const Pair& p, double overlap) {
  return 8.0 / 15.0 * p.E_star * std::sqrt(p.R_star) * std::pow(overlap, 2.5);
}

double tangential_stiffness(const Pair& p, double overlap) { return 8 * p.G_star * std::sqrt(p.R_star * overlap); }

Tangential tangential_force(const Pair& p, double stiffness, Vec3& xi, const Vec3& slip_velocity, double normal_total) {
  Tangential t;
  t.damping = -damping_coefficient(p, stiffness) * slip_velocity;
  t.force = -stiffness * xi + t.damping;
  const double limit = p.static_friction * std::max(normal_total, 0.0);
  const double magnitude = t.force.norm();
  if (magnitude > limit) {
    t.force *= magnitude > 0 ? limit / magnitude : 0.0;
    xi = -(t.force - t.damping) / stiffness;  // spring + damping = the Coulomb limit
    t.sliding = true;
  }
  return t;
}

double rolling_coefficient(double mu_r, double normal_total, double lever, const Vec3& omega, double inertia, double dt) {
  const double w = omega.norm();
  if (w == 0 || normal_total <= 0) return 0;
  const double magnitude = std::min(mu_r * normal_total * lever, inertia * w / dt);
  return magnitude / w;
}

Vec3 rolling_torque(double mu_r, double normal_total, double lever, const Vec3& omega, double inertia, double dt) {
  return rolling_torque_of(rolling_coefficient(mu_r, normal_total, lever, omega, inertia, dt), omega);
}

}  // namespace dembreak::hm
