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

double normal_energy(const Pair& p, double overlap) {
  return 8.0 / 15.0 * p.E_star * std::sqrt(p.R_star) * std::pow(overlap, 2.5);
}

Vec3 rolling_torque(double mu_r, double normal_total, double lever, const Vec3& omega, double inertia, double dt) {
  return rolling_torque_of(rolling_coefficient(mu_r, normal_total, lever, omega, inertia, dt), omega);
}

}  // namespace dembreak::hm
