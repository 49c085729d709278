#include "sim/impact.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace dembreak {

ImpactModel make_impact(const Scene& scene, const Assembly& a, const ImpactSetup& s) {
  ImpactModel model;
  Particles& p = model.particles;
  p = make_particles(a, scene.particle.density);
  const std::size_t n = p.size();
  if (scene.plate) {
    // The plate z = 0 touches the lowest sphere surface at t = 0.
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) lowest = std::min(lowest, p.position[i][2] - p.radius[i]);
    for (auto& x : p.position) x[2] -= lowest;
    model.walls.push_back(PlanarWall{});  // "plate": the point 0, normal +z, fixed
  }
  const double theta = s.angle_deg * std::numbers::pi / 180;
  const Vec3 impact(s.velocity * std::cos(theta), 0, -s.velocity * std::sin(theta));  // Eqs 19–20
  for (std::size_t i = 0; i < n; ++i) p.velocity[i] = a.velocity[i] + impact;
  model.bonds = make_bonds(a, scene.bond, scene.assembly.seed, p.position);
  model.bounds = time_step_bounds(p, model.bonds, scene.particle, scene.bond);
  return model;
}

Engine impact_engine(const Scene& scene, const Assembly& assembly, const ImpactSetup& setup) {
  ImpactModel model = make_impact(scene, assembly, setup);
  return Engine(engine_config(scene, setup), model.bounds, std::move(model.particles), std::move(model.bonds),
                std::move(model.walls));
}

}  // namespace dembreak
