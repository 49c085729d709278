#pragma once
// One step of a contact's tangential spring, the same for particle pairs and for walls
// (docs/physics.md "Contacts" and "Energy bookkeeping"): ξ_t += Δs, the Hertz–Mindlin tangential
// force with damping and the Coulomb limit, and the energy booking that keeps the balance second
// order in Δt. Inline: it runs inside the engine's contact loops.
#include "core/vec.hpp"
#include "physics/hertz_mindlin.hpp"

namespace dembreak::hm {

/// Energy the tangential spring loses over a step: the trapezoidal work of the spring force on
/// the bodies, ½(S_old ξ_old + S_new ξ_new)·Δs (what velocity Verlet does with it), minus the
/// change of ½ S_t |ξ_t|². It is the Coulomb slip loss plus the change of ½ S_t ξ_t² caused by δ
/// changing at fixed ξ_t, booked so that the balance is second order in Δt (booking them
/// separately, ½ S (|ξ_before|² − |ξ_after|²) and −½ ΔS |ξ_old|², leaves O(Δt) errors).
inline double spring_loss(double s_old, const Vec3& xi_old, double s_new, const Vec3& xi_new, const Vec3& ds) {
  return 0.5 * (s_old * xi_old + s_new * xi_new).dot(ds) + 0.5 * s_old * xi_old.squaredNorm() -
         0.5 * s_new * xi_new.squaredNorm();
}

/// The running energy terms of one contact over one step.
struct StepEnergy {
  double loss = 0;    // J lost by the spring this step (spring_loss)
  double power = 0;   // W dissipated by damping at the end of the step (−F_damping · v_s)
  double energy = 0;  // J held by the spring at the end of the step (½ S_t |ξ_t|²)
};

/// ξ_t += Δs (the slip over the step, at mid-step velocities), the tangential force with damping at
/// the predicted slip velocity `vs` and the Coulomb limit μ_s max(F_n, 0) (ξ_t reset so that spring
/// plus damping equals it), and the bookkeeping, added to `e`. Returns the tangential force on the
/// second body; `st_prev` carries S_t from step to step.
inline Vec3 tangential_step(const Pair& p, double overlap, double normal_total, const Vec3& ds, const Vec3& vs,
                            Vec3& xi, double& st_prev, StepEnergy& e) {
  const double st = tangential_stiffness(p, overlap);
  const Vec3 xi_old = xi;
  xi += ds;
  const Tangential T = tangential_force(p, st, xi, vs, normal_total);
  e.loss += spring_loss(st_prev, xi_old, st, xi, ds);
  st_prev = st;
  e.power -= T.damping.dot(vs);
  e.energy += 0.5 * st * xi.squaredNorm();
  return T.force;
}

}  // namespace dembreak::hm
