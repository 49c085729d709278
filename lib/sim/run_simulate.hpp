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
  /// Checkpoints (sim/checkpoint.cpp): written atomically to `checkpoint` every
  /// `checkpoint_interval` s of simulated time; a run whose `checkpoint` file exists resumes from
  /// it, as does one given `restart`. The checkpoint is removed once impact.h5 is written.
  std::string checkpoint, restart;
  double checkpoint_interval = 2e-4;
  /// Called with the physics-terms text (sim/explain.hpp) before the run, when set.
  std::function<void(const std::string&)> explain;
  ProgressFn progress;
};

struct SimulateReport {
  std::int64_t steps = 0, bonds = 0;
  std::int64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;
  double time_step = 0, max_energy_error = 0;
  std::int64_t steps_planned = 0;
  std::int64_t resumed_at_step = 0;  // > 0 when the run continued from a checkpoint
  std::int64_t checkpoints = 0;      // checkpoints written
  std::string ignored_checkpoint;    // why a found --checkpoint file did not fit this run (it is overwritten)
  StepTimes times;                   // where this process's stepping time went (wall clock)
};

SimulateReport run_simulate(const Scene& scene, const SimulateRequest& request);

}  // namespace dembreak
