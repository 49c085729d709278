#include "sim/abort_policy.hpp"

#include "core/errors.hpp"
#include "core/format.hpp"

namespace dembreak {

std::string time_step_advice(double xi) {
  const std::string f = "time-step factor " + num(xi);
  if (xi >= 0.5) return f + " is at or above the measured stable limit (0.5-1 on the shipped scenes); try <= 0.3";
  if (xi > 0.3) return f + " is near the measured stable limit (0.5-1 on the shipped scenes); try <= 0.3";
  return f + " should be stable: check the scene's stiffnesses and the assembly, or try a smaller one";
}

void AbortPolicy::non_finite(std::int64_t step, double time) const {
  throw RunError("step " + std::to_string(step) + " (t = " + format_number("%.4g", time) +
                 " s): a position, velocity or force is not finite; " + time_step_advice(time_step_factor));
}

void AbortPolicy::check_energy(std::int64_t step, double error, const EnergySample& e, const EnergySample& first) const {
  if (!(error > energy_tolerance)) return;
  throw RunError("step " + std::to_string(step) + " (t = " + format_number("%.4g", e.time) + " s): energy balance error " +
                 format_number("%.4g", error) + " exceeds numerics.energy_tolerance " + num(energy_tolerance) +
                 " (E_total " + format_number("%.4g", e.total) + " J vs " + format_number("%.4g", first.total) +
                 " J at t = 0); " + time_step_advice(time_step_factor));
}

}  // namespace dembreak
