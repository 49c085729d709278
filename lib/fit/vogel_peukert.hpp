#pragma once
// The breakage master curve of Wang, Ge & Chen (2022) §5: the Vogel–Peukert breakage probability
// (Eq. 26) of the mass-specific kinetic energy, with the equivalent velocity of an oblique impact
// (Eq. 25) in place of the impact velocity.
#include <numbers>

namespace dembreak::fit {

/// Vogel–Peukert parameters: f_Mat in kg/(J·m), W_m,min in J/kg, x (particle size, m), k (impacts).
struct VogelPeukert {
  double f_mat = 0;
  double w_min = 0;
  double size = 0.05;
  double impact_number = 1;
  double rate() const { return f_mat * size * impact_number; }  // f_Mat·x·k of Eq. 26, kg/J
};

/// Eq. 26: P = 1 − exp(−f_Mat x k (W − W_min)) for W > W_min, else 0.
double breakage_probability(const VogelPeukert& m, double specific_energy);

/// ∂P/∂f_Mat and ∂P/∂W_min at W. At the kink W = W_min the derivatives of the branch above it are
/// used (∂P/∂W_min = −f_Mat x k): a case sitting on the threshold still pulls W_min down.
struct ProbabilityGradient {
  double d_f_mat = 0;
  double d_w_min = 0;
  double d_energy = 0;  // ∂P/∂W
};
ProbabilityGradient breakage_probability_gradient(const VogelPeukert& m, double specific_energy);

inline double degrees_to_radians(double deg) { return deg * std::numbers::pi / 180.0; }

/// Eq. 25: v_eq = v √(sin²θ + ψ² sin²θ cos²θ), θ the angle from the plate in degrees.
double equivalent_velocity(double velocity, double angle_deg, double psi);
/// W_m,kin = v_eq²/2 (J/kg), the energy Eq. 26 is evaluated at.
double specific_energy(double velocity, double angle_deg, double psi);
/// ∂W_m,kin/∂ψ = v² sin²θ cos²θ ψ.
double specific_energy_d_psi(double velocity, double angle_deg, double psi);

}  // namespace dembreak::fit
