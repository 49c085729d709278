#pragma once
// Strength of a platen test (docs/tools/measure-strength.md): the peak platen force of a uniaxial
// compression or Brazilian (split-cylinder) test and what follows from it:
//   UCS = F / (π D² / 4)          (uniaxial, D the cylinder diameter)
//   BTS = 2 F / (π D t)           (Brazilian, t the cylinder length; ASTM C496)
// with F the peak of the mean platen force ½ (F_top + F_bottom), the strain ε = δ / g (δ the platen
// approach, g the initial platen gap), and the secant modulus at half the peak E_50 = (σ_peak / 2) / ε_50.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dembreak {

/// /loading/* of a test file: samples at a fixed interval.
struct ForceSeries {
  std::vector<double> time;          // s
  std::vector<double> displacement;  // platen approach δ, m
  std::vector<double> force_top;     // N, >= 0
  std::vector<double> force_bottom;  // N, >= 0
};

struct Specimen {
  std::string type;       // "uniaxial" | "brazilian"
  double diameter = 0;    // D, m
  double length = 0;      // t (= H), m
  double platen_gap = 0;  // g: platen distance at t = 0, m (H for uniaxial, D for brazilian up to the packing)
};

struct StrengthResult {
  std::size_t peak_index = 0;
  double peak_force = 0;         // max of ½ (F_top + F_bottom), N
  double peak_time = 0;          // s
  double peak_displacement = 0;  // m
  double strength = 0;           // UCS or BTS, Pa
  double strain_at_peak = 0;     // δ_peak / g
  double force_top_at_peak = 0, force_bottom_at_peak = 0;
  double force_imbalance_at_peak = 0;  // |F_top − F_bottom| / (F_top + F_bottom) · 2 at the peak
  double displacement_at_half_peak = 0;  // δ_50: first δ before the peak where the force reaches F_peak / 2 (linear interpolation)
  double secant_stiffness = 0;   // (F_peak / 2) / δ_50, N/m
  std::optional<double> secant_modulus;  // uniaxial: (σ_peak / 2) / (δ_50 / g), Pa; none for a Brazilian test
  double final_force_fraction = 0;  // force at the last sample / peak force (< the stop fraction when the run ended by the drop)
};

/// Throws InputError (prefixed by `origin`) when the series is empty, of unequal lengths, not finite,
/// or never loaded (peak force ≤ 0); when the geometry is not positive.
StrengthResult measure_strength(const ForceSeries& series, const Specimen& specimen, const std::string& origin = "series");

/// The strength.json document of a test file (docs/strength.schema.json); writes it atomically to
/// `output` and returns it.
nlohmann::json run_measure_strength(const std::string& test_path, const std::string& output, const std::string& command_line);

}  // namespace dembreak
