#include "physics/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dembreak {

double TimeStepBounds::critical() const { return std::min({bond, rotational, rayleigh}); }

double rayleigh_time_step(double radius, double density, double E, double nu) {
  const double G = E / (2 * (1 + nu));
  return std::numbers::pi * radius * std::sqrt(density / G) / (0.1631 * nu + 0.8766);
}

}  // namespace dembreak
