#pragma once
// The impact set-up (docs/physics.md "Impact set-up"; the paper's Eqs 19–20): the body is moved so
// that its lowest sphere touches the plate z = 0, and every sphere gets the impact velocity
// v (cos θ, 0, −sin θ) on top of any velocity the assembly carries. The plate is one fixed wall.
#include <vector>

#include "core/scene.hpp"
#include "sim/assembly.hpp"
#include "sim/engine.hpp"
#include "sim/model.hpp"
#include "sim/wall.hpp"

namespace dembreak {

struct ImpactSetup : RunOptions {
  double velocity = 0;    // m/s, along (cos θ, 0, −sin θ)
  double angle_deg = 90;  // θ, from the plate
};

/// What an impact run starts from.
struct ImpactModel {
  Particles particles;
  BondSet bonds;
  std::vector<PlanarWall> walls;  // the plate z = 0, or none when the scene's plate is null
  TimeStepBounds bounds;
};

ImpactModel make_impact(const Scene& scene, const Assembly& assembly, const ImpactSetup& setup);

/// The engine of one impact: make_impact, then Engine with the scene's constants.
Engine impact_engine(const Scene& scene, const Assembly& assembly, const ImpactSetup& setup);

}  // namespace dembreak
