#pragma once
// The text of `simulate --explain` and of impact.h5's `physics_terms` attribute: which physics
// terms a run switches on, with the scene key and value that decide each (docs/physics.md
// "Model only what the scene requires").
#include <cstddef>
#include <string>

#include "core/scene.hpp"
#include "sim/engine.hpp"

namespace dembreak {

std::string explain(const PhysicsTerms& terms, const Scene& scene, std::size_t bond_count);

}  // namespace dembreak
