#pragma once
// When a run stops, and what it tells the user (docs/physics.md "Stability"): a non-finite state or
// an energy-balance error above the scene's tolerance ends the run with a RunError (exit 1) whose
// message names the step, the time and what to change.
#include <cstdint>
#include <string>

#include "sim/energy_ledger.hpp"

namespace dembreak {

/// Advice for a run that went unstable at time-step factor ξ. The stable limit measured on the
/// shipped scenes lies between 0.5 and 1 (demo, paper-80mm; 0.69 on a 27-sphere test cluster:
/// docs/speed-accuracy.md); ξ ≤ 0.3 keeps the energy error below 0.5 %.
std::string time_step_advice(double time_step_factor);

struct AbortPolicy {
  double time_step_factor = 0;  // numerics.time_step_factor, for the advice
  double energy_tolerance = 0;  // numerics.energy_tolerance

  /// Throws RunError: a position, velocity or force is not finite at this step.
  [[noreturn]] void non_finite(std::int64_t step, double time) const;
  /// Throws RunError when `error` (of `sample`, against `first`) exceeds the tolerance.
  void check_energy(std::int64_t step, double error, const EnergySample& sample, const EnergySample& first) const;
};

}  // namespace dembreak
