#pragma once
// The pure set-up of a run (docs/physics.md "Set-up"): the particles with their inertia, the
// bonds with their stiffness (Eq. 6), strengths and initial frames, and the critical time step
// (Eqs 14–16). Plain data and functions: no Engine is needed to build or inspect them.
#include <cstdint>
#include <vector>

#include "core/scene.hpp"
#include "core/vec.hpp"
#include "physics/ebpm.hpp"
#include "physics/time_step.hpp"
#include "sim/assembly.hpp"

namespace dembreak {

/// The simulated spheres (structure of arrays).
struct Particles {
  Vec3Array position, velocity, angular_velocity;
  std::vector<double> radius, mass, inertia;  // m = 4/3 π r³ ρ, I = 2/5 m r²
  std::size_t size() const { return radius.size(); }
};

/// The assembly's spheres with the density's masses, at the assembly's positions and velocities.
/// InputError when the assembly has no particle.
Particles make_particles(const Assembly& assembly, double density);

/// The bonds of the run, in the assembly's order (the order of /bonds/*).
struct BondSet {
  std::vector<std::int64_t> pairs;        // M×2 particle indices, flattened (as /bonds/particles)
  std::vector<std::uint32_t> a, b;        // the ends α and β
  std::vector<double> radius, length;     // r_b, L_b
  std::vector<ebpm::Stiffness> stiffness;
  std::vector<ebpm::Strengths> strength;
  std::vector<ebpm::Frame> frame;         // initial local frames (x̂ along the bond)
  double tension_bending = 1.0;           // c of σ_T (ebpm::stresses; bond.tensile_stress)
  std::size_t size() const { return a.size(); }
};

/// Bonds with the Timoshenko stiffness of Eq. 6 and strengths drawn per bond, in bond order, from
/// a normal distribution of coefficient of variation `params.strength_cov` truncated at > 0 (the
/// Table 2 means exactly when the cov is 0; `seed` is the scene's assembly seed). The frames are
/// those of the bond axes at `position`.
BondSet make_bonds(const Assembly& assembly, const BondParams& params, std::uint64_t seed, const Vec3Array& position);

/// Eqs 14–16 over the particles and bonds (no bonds: only the Rayleigh bound).
TimeStepBounds time_step_bounds(const Particles& particles, const BondSet& bonds, const ParticleMaterial& material,
                                const BondParams& bond);

}  // namespace dembreak
