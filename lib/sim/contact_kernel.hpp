#pragma once
// The particle–particle contact loop of the engine in SIMD lanes (docs/physics.md "Contacts";
// bench/README.md, session 9), the bond kernel's treatment for the Hertz–Mindlin law. Per block of
// 64 pairs of the neighbour list: the pairs that do not touch are settled first (no force, their
// history ends), since in a bonded body they are most of the list; the touching ones are gathered
// into contiguous scratch, one pair per lane, and every branch of the scalar law (a zero tangential
// spring, Coulomb sliding, a body that does not spin, a clipped normal force) is a select; the
// results are written back. Every lane does exactly the floating-point operations of
// advance_contact_scalar (the hm:: functions and Eigen's orders), so the results are bitwise those
// of the scalar law on any instruction set (the build turns off FMA contraction);
// tests/unit/sim_contact_kernel.cpp compares the two bit for bit.
#include <cstddef>
#include <cstdint>

#include "physics/hertz_mindlin.hpp"

namespace dembreak {

/// What the contact kernel reads: per particle 3 doubles each of x, v, ω (half-step, for the slip
/// increment) and of the predicted v, ω (for damping and rolling friction), and r, m, I; per pair
/// its two particles; and the scene's particle–particle constants (R*, m* are set per pair).
struct ContactInput {
  const double* x = nullptr;
  const double* v = nullptr;
  const double* w = nullptr;
  const double* v_pred = nullptr;
  const double* w_pred = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const double* inertia = nullptr;
  const std::uint32_t* i = nullptr;
  const std::uint32_t* j = nullptr;
  hm::Pair pair;
  double dt = 0;            // the time step (rolling friction's cap I|ω|/Δt)
  double increment_dt = 0;  // the slip increment's Δt (0 in the set-up's force evaluation)
};

/// Per pair, read and written: the tangential spring ξ_t (3 doubles), S_t, the damping power and
/// the spring energy of the last step; written: the energy dissipated over the step, the force on
/// j and the torques on i and j (3 doubles each), and rolling friction's coefficients c on i and j.
struct ContactState {
  double* xi = nullptr;
  double* st_prev = nullptr;
  double* power_prev = nullptr;
  double* energy = nullptr;
  double* dissipated = nullptr;
  double* force = nullptr;
  double* torque_i = nullptr;
  double* torque_j = nullptr;
  double* roll_i = nullptr;  // only with Rolling
  double* roll_j = nullptr;
};

/// Advances pairs [begin, end) over one step (docs/physics.md "Contacts"): for a touching pair the
/// Hertz normal force with damping, with Friction the tangential spring carried onto the new
/// tangent plane and stepped (hm::tangential_step), with Rolling the rolling coefficients; an apart
/// pair's history ends (its spring energy dissipated) and it holds no load. Runs on the widest
/// vector unit the CPU has.
template <bool Friction, bool Rolling>
void advance_contacts(const ContactInput& in, const ContactState& s, std::size_t begin, std::size_t end);

/// The same for pair k with the scalar hm:: functions on Eigen vectors: the reference the lanes
/// equal bit for bit.
template <bool Friction, bool Rolling>
void advance_contact_scalar(const ContactInput& in, const ContactState& s, std::size_t k);

}  // namespace dembreak
