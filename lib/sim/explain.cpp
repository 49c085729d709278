#include "sim/explain.hpp"

#include "core/format.hpp"

namespace dembreak {

std::string explain(const PhysicsTerms& terms, const Scene& sc, std::size_t bond_count) {
  auto line = [](const char* term, bool on, const std::string& why) {
    std::string s = std::string("  ") + term;
    s.resize(36, ' ');
    return s + (on ? "on   " : "off  ") + why + "\n";
  };
  auto key = [](const char* name, double value) { return std::string(name) + " = " + num(value); };
  const Vec3& g = sc.impact.gravity;
  std::string out;
  out += line("bonds (EBPM, Eqs 4-13)", terms.bonds, thousands(static_cast<std::int64_t>(bond_count)) + " bonds in the assembly");
  out += line("bond strength scatter", terms.strength_scatter,
              terms.bonds ? key("bond.strength_cov", sc.bond.strength_cov) : "no bonds");
  out += line("plate (Hertz-Mindlin, z = 0)", terms.walls, terms.walls ? "scene plate: an object" : "scene plate: null");
  out += line("particle-particle friction", terms.pp_friction,
              key("contact.particle_particle.static_friction", sc.particle_particle.static_friction));
  out += line("particle-particle rolling", terms.pp_rolling,
              key("contact.particle_particle.rolling_friction", sc.particle_particle.rolling_friction));
  out += line("particle-plate friction", terms.pw_friction,
              terms.walls ? key("contact.particle_plate.static_friction", sc.particle_plate.static_friction) : "no plate");
  out += line("particle-plate rolling", terms.pw_rolling,
              terms.walls ? key("contact.particle_plate.rolling_friction", sc.particle_plate.rolling_friction) : "no plate");
  out += line("gravity", terms.gravity, "impact.gravity = (" + num(g[0]) + ", " + num(g[1]) + ", " + num(g[2]) + ") m/s^2");
  out += "  Friction and rolling friction have one kernel per combination, chosen once per step, so an off\n"
         "  term costs nothing there; gravity off adds a zero (one multiply-add per particle). Always: intact\n"
         "  bonded pairs are not in the contact list; plate contacts only for particles within the Verlet\n"
         "  skin of z = 0; energies sampled every numerics.energy_interval = " +
         num(sc.numerics.energy_interval) + " s.\n";
  return out;
}

}  // namespace dembreak
