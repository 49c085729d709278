#pragma once
// Solid spheres (docs/physics.md, "Particles"): the mass and moment of inertia every component uses.
#include <numbers>

namespace dembreak {

/// m = 4/3 π r³ ρ, evaluated as ((4/3 π r) r) r ρ: this order is part of the contract, since the
/// engine's results are bitwise reproducible and every mass in the files is computed the same way.
inline double sphere_mass(double radius, double density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

/// I = 2/5 m r² of a solid sphere of mass m and radius r.
inline double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

}  // namespace dembreak
