#pragma once
// Hertz–Mindlin (no slip) contact with EDEM's viscous damping, Coulomb friction and EDEM's
// constant directional rolling friction (docs/physics.md "Contacts"; seed paper §2.2; Antypov & Elliott 2011 for
// the restitution the damping gives). Pure functions of the pair's state and constants; the
// engine in lib/sim applies them to particle pairs and the plate. The ones the contact kernel calls
// for every pair and step are defined here, inline, so that the compiler optimises across them.
#include <algorithm>
#include <cmath>

#include "core/vec.hpp"

namespace dembreak::hm {

/// β = ln e / √(ln² e + π²); e = 0 gives the limit −1, e = 1 gives 0.
double damping_ratio(double restitution);

/// 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂.
double effective_modulus(double E1, double nu1, double E2, double nu2);
/// 1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂.
double effective_shear_modulus(double E1, double nu1, double E2, double nu2);

/// The constants of one contact pair (plate: R₂, m₂ → ∞, so R* = r, m* = m).
struct Pair {
  double E_star = 0, G_star = 0, R_star = 0, m_star = 0;
  double beta = 0;             // damping ratio from e
  double static_friction = 0;  // μ_s
  double rolling_friction = 0; // μ_r
  bool clip_normal_force = false;
};

/// Damping coefficient −2 √(5/6) β √(S m*) for a spring of stiffness S.
inline double damping_coefficient(const Pair& p, double stiffness) {
  return -2 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(stiffness * p.m_star);
}

struct Normal {
  double elastic = 0;    // 4/3 E* √R* δ^{3/2}
  double stiffness = 0;  // S_n = 2 E* √(R* δ)
  double damping = 0;    // −c_n v_n (opposes the relative normal velocity)
  double total = 0;      // elastic + damping (clipped at 0 only when the scene asks)
};

/// Normal force on the second body along n̂ (n̂ from the first to the second) for overlap δ > 0
/// and relative normal velocity v_n = (v₂ − v₁)·n̂ (negative while approaching).
inline Normal normal_force(const Pair& p, double overlap, double normal_velocity) {
  Normal n;
  const double root = std::sqrt(p.R_star * overlap);
  n.elastic = 4.0 / 3.0 * p.E_star * root * overlap;
  n.stiffness = 2 * p.E_star * root;
  n.damping = -damping_coefficient(p, n.stiffness) * normal_velocity;
  n.total = n.elastic + n.damping;
  if (p.clip_normal_force && n.total < 0) n.total = 0;
  return n;
}

/// Elastic energy of the normal spring, 8/15 E* √R* δ^{5/2}.
double normal_energy(const Pair& p, double overlap);

/// Tangential stiffness S_t = 8 G* √(R* δ).
inline double tangential_stiffness(const Pair& p, double overlap) { return 8 * p.G_star * std::sqrt(p.R_star * overlap); }

struct Tangential {
  Vec3 force = Vec3::Zero();  // total tangential force on the second body (spring + damping)
  Vec3 damping = Vec3::Zero();
  bool sliding = false;
};

/// Tangential force from the spring displacement ξ_t (updated in place when the Coulomb limit
/// μ_s max(F_n, 0) is hit: the total is scaled to the limit and ξ_t reset so that spring plus
/// damping equals it) and the slip velocity v_s used for damping.
inline Tangential tangential_force(const Pair& p, double stiffness, Vec3& xi, const Vec3& slip_velocity, double normal_total) {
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

/// EDEM rolling friction on one body: −μ_r max(F_n, 0) ℓ ω̂, zero for ω = 0, its magnitude
/// capped at I |ω| / Δt so that it cannot reverse ω within one step.
Vec3 rolling_torque(double rolling_friction, double normal_total, double lever, const Vec3& omega, double inertia,
                    double dt);
/// The same torque as −c ω: c = min(μ_r max(F_n, 0) ℓ, I |ω| / Δt) / |ω| (0 for ω = 0 or F_n ≤ 0).
/// All rolling torques on a body point along its −ω, so their sum is −(Σ c) ω.
inline double rolling_coefficient(double mu_r, double normal_total, double lever, const Vec3& omega, double inertia, double dt) {
  const double w = omega.norm();
  if (w == 0 || normal_total <= 0) return 0;
  const double magnitude = std::min(mu_r * normal_total * lever, inertia * w / dt);
  return magnitude / w;
}
inline Vec3 rolling_torque_of(double coefficient, const Vec3& omega) {
  return coefficient == 0 ? Vec3::Zero() : Vec3(-coefficient * omega);
}

}  // namespace dembreak::hm
