#include "sim/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/rng.hpp"
#include "core/sphere.hpp"

namespace dembreak {

Particles make_particles(const Assembly& a, double density) {
  const std::size_t n = a.size();
  if (n == 0) throw InputError("the assembly has no particles");
  Particles p;
  p.position = a.position;
  p.velocity = a.velocity;
  p.angular_velocity = a.angular_velocity;
  p.radius = a.radius;
  p.mass.resize(n);
  p.inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = a.radius[i];
    p.mass[i] = sphere_mass(r, density);
    p.inertia[i] = sphere_inertia(p.mass[i], r);
  }
  return p;
}

BondSet make_bonds(const Assembly& a, const BondParams& bp, std::uint64_t seed, const Vec3Array& x) {
  const std::size_t m = a.bond_count();
  BondSet s;
  s.pairs = a.bond_pairs;
  s.radius = a.bond_radius;
  s.length = a.bond_length;
  s.a.resize(m);
  s.b.resize(m);
  s.stiffness.resize(m);
  s.strength.resize(m);
  s.frame.resize(m);
  s.tension_bending = bp.tension_bending();
  const bool scatter = bp.strength_cov > 0;
  Rng rng(seed);
  auto draw = [&](double mean) {
    if (!scatter) return mean;
    for (;;) {
      const double v = mean * (1 + bp.strength_cov * rng.normal());
      if (v > 0) return v;
    }
  };
  for (std::size_t k = 0; k < m; ++k) {
    s.a[k] = static_cast<std::uint32_t>(a.bond_pairs[2 * k]);
    s.b[k] = static_cast<std::uint32_t>(a.bond_pairs[2 * k + 1]);
    s.stiffness[k] = ebpm::make_stiffness(bp.youngs_modulus, bp.poisson_ratio, a.bond_radius[k], a.bond_length[k],
                                          bp.shear_form_factor);
    s.strength[k].tensile = draw(bp.tensile_strength);
    s.strength[k].compressive = draw(bp.compressive_strength);
    s.strength[k].shear = draw(bp.shear_strength);
    s.frame[k] = ebpm::initial_frame((x[s.b[k]] - x[s.a[k]]).normalized());
  }
  return s;
}

TimeStepBounds time_step_bounds(const Particles& p, const BondSet& bonds, const ParticleMaterial& mat,
                                const BondParams& bond) {
  if (p.size() == 0) throw InputError("the assembly has no particles");
  const double m_min = *std::min_element(p.mass.begin(), p.mass.end());
  const double i_min = *std::min_element(p.inertia.begin(), p.inertia.end());
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  // The stiffest translational and rotational entries of Eq. 6 over the bonds.
  double k_max = 0, k_rot_max = 0;
  for (const auto& k : bonds.stiffness) {
    const double L = k.length, ei_l = bond.youngs_modulus * k.inertia / L;
    k_max = std::max({k_max, k.axial, 12 * ei_l / (L * L * (1 + k.phi))});
    k_rot_max = std::max({k_rot_max, ei_l / (1 + bond.poisson_ratio), ei_l * (4 + k.phi) / (1 + k.phi)});
  }
  TimeStepBounds t;
  if (k_max > 0) t.bond = 2 * std::sqrt(m_min / k_max);
  if (k_rot_max > 0) t.rotational = 2 * std::sqrt(i_min / k_rot_max);
  t.rayleigh = rayleigh_time_step(r_min, mat.density, mat.youngs_modulus, mat.poisson_ratio);
  return t;
}

}  // namespace dembreak
