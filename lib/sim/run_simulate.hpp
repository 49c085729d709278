#pragma once
// `simulate` as a library call (the main parses the CLI and prints the summary): read the
// assembly, set up the impact, run it, write impact.h5 (and the ParaView snapshots) atomically.
#include <cstdint>
#include <functional>
#include <string>

#include "core/progress.hpp"
#include "core/scene.hpp"
#include "sim/impact.hpp"

namespace dembreak {

struct SimulateRequest {
  std::string assembly, output, command_line;
  ImpactSetup setup;  // velocity, angle, end time (> 0), threads, snapshots, skin
  /// Called with the physics-terms text (sim/explain.hpp) before the run, when set.
  std::function<void(const std::string&)> explain;
  ProgressFn progress;
};

struct SimulateReport {
  std::int64_t steps = 0, bonds = 0;
  std::int64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;
  double time_step = 0, max_energy_error = 0;
  std::int64_t steps_planned = 0;
};

SimulateReport run_simulate(const Scene& scene, const SimulateRequest& request);

}  // namespace dembreak
