#include "fit/vogel_peukert.hpp"

#include <cmath>

namespace dembreak::fit {

double breakage_probability(const VogelPeukert& m, double specific_energy) {
  const double excess = specific_energy - m.w_min;
  if (!(excess > 0)) return 0.0;
  return -std::expm1(-m.rate() * excess);  // Eq. 26, accurate for small rate·excess
}

ProbabilityGradient breakage_probability_gradient(const VogelPeukert& m, double specific_energy) {
  const double excess = specific_energy - m.w_min;
  if (excess < 0) return {};
  const double survival = std::exp(-m.rate() * excess);
  return {m.size * m.impact_number * excess * survival, -m.rate() * survival, m.rate() * survival};
}

namespace {
double sin2_cos2(double angle_deg, double& sin2) {
  const double th = degrees_to_radians(angle_deg);
  sin2 = angle_deg == 90.0 ? 1.0 : std::sin(th) * std::sin(th);
  const double cos2 = angle_deg == 90.0 ? 0.0 : std::cos(th) * std::cos(th);
  return cos2;
}
}  // namespace

double specific_energy(double velocity, double angle_deg, double psi) {
  double sin2 = 0;
  const double cos2 = sin2_cos2(angle_deg, sin2);
  return 0.5 * velocity * velocity * sin2 * (1.0 + psi * psi * cos2);  // v_eq²/2, Eq. 25
}

double equivalent_velocity(double velocity, double angle_deg, double psi) {
  return std::sqrt(2.0 * specific_energy(velocity, angle_deg, psi));
}

double specific_energy_d_psi(double velocity, double angle_deg, double psi) {
  double sin2 = 0;
  const double cos2 = sin2_cos2(angle_deg, sin2);
  return velocity * velocity * sin2 * cos2 * psi;
}

}  // namespace dembreak::fit
