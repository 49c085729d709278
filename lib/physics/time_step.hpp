#pragma once
// The critical time step of the seed paper's Eqs 14–16 (docs/physics.md "Time step").
#include <limits>

namespace dembreak {

struct TimeStepBounds {
  double bond = std::numeric_limits<double>::infinity();          // 2 √(m_min / K_max), Eq. 14
  double rotational = std::numeric_limits<double>::infinity();    // 2 √(I_min / K_rot,max), Eq. 15
  double rayleigh = std::numeric_limits<double>::infinity();      // π r_min √(ρ/G) / (0.1631 ν + 0.8766), Eq. 16
  double critical() const;  // the smallest of the three
};

/// Rayleigh time step of a sphere of radius r (Eq. 16).
double rayleigh_time_step(double radius, double density, double youngs_modulus, double poisson_ratio);

}  // namespace dembreak
