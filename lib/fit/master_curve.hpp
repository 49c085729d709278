#pragma once
// The two-stage master-curve fit of Wang, Ge & Chen (2022) §5.2: f_Mat and W_m,min of Eq. 26 on
// the normal (θ = 90°) impacts, then ψ of the equivalent velocity (Eq. 25) on the oblique ones
// with the stage-1 values fixed; optionally all three at once (the joint fit).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fit/least_squares.hpp"
#include "fit/vogel_peukert.hpp"

namespace dembreak::fit {

/// One impact case: what the fit needs from one psd.json.
struct ImpactCase {
  double velocity = 0;        // m/s
  double angle_deg = 90;      // from the plate; 90 is a normal impact
  double breakage_ratio = 0;  // the P of Eq. 26 being fitted
  std::optional<double> damage_ratio;  // carried into the output, not fitted
  std::string file;                    // where it came from (error messages, output)
};

bool is_normal_impact(const ImpactCase& c);  // θ = 90° (to 1e-9°)

/// One fitted stage: parameter values in the stage's order with their statistics.
struct StageFit {
  std::vector<std::string> names;  // e.g. {"f_mat", "w_min"}
  std::vector<double> values;
  std::vector<double> standard_errors;
  std::vector<double> ci_low, ci_high;  // value ∓ t_{0.975, dof} · stderr (95 %)
  double chi_squared = 0;
  std::size_t cases = 0;
  std::size_t degrees_of_freedom = 0;
  std::size_t iterations = 0;  // of the winning start
  std::size_t starts = 0;      // how many start points were tried
  double r_squared = 0;        // 1 − Σr²/Σ(P − P̄)² over the stage's cases
  std::string status;
  double value(const std::string& name) const;
  double standard_error(const std::string& name) const;
};

/// Stage 1: f_Mat and W_min on normal impacts (x and k given). Starts from W_min = ½v² of the
/// slowest case with P > 0 and f_Mat from a log-linear fit (docs/physics.md, "Master curve"), and also from one point
/// inside every gap between lower case energies (the kinks of Eq. 26); keeps the lowest χ².
/// InputError when the cases cannot determine the parameters, RunError when no start converges.
StageFit fit_normal_impacts(std::span<const ImpactCase> normal, double size, double impact_number,
                            const SolverOptions& solver = {});

/// Stage 2: ψ on oblique impacts with f_Mat, W_min fixed; starts from the best of a grid over
/// ψ ∈ [0, 5]. ψ enters squared: the sign of the estimate is arbitrary, report |ψ|.
StageFit fit_psi(std::span<const ImpactCase> oblique, const VogelPeukert& model, const SolverOptions& solver = {});

/// All cases at once: f_Mat, W_min and (unless `fixed_psi`) ψ, from `start` and `psi_start`.
StageFit fit_joint(std::span<const ImpactCase> cases, const VogelPeukert& start, double psi_start,
                   std::optional<double> fixed_psi, const SolverOptions& solver = {});

/// Sum of squared residuals Σ (P(v_eq) − P_i)² of `cases` under `model` and ψ.
double chi_squared(std::span<const ImpactCase> cases, const VogelPeukert& model, double psi);
/// 1 − Σr²/Σ(P − P̄)² (NaN when every P is the same).
double r_squared(std::span<const ImpactCase> cases, const VogelPeukert& model, double psi);

struct MasterCurveOptions {
  double size = 0.05;         // x of Eq. 26, m
  double impact_number = 1;   // k of Eq. 26
  std::optional<double> fixed_psi;  // skip stage 2
  bool joint = false;
  SolverOptions solver;
};

struct MasterCurveFit {
  VogelPeukert model;  // stage-1 f_Mat, W_min with x, k
  double psi = 0;      // |ψ| of stage 2, or the fixed value
  bool psi_fixed = false;
  StageFit normal;
  std::optional<StageFit> oblique;  // absent when ψ is fixed
  std::optional<StageFit> joint;
  double r_squared_master = 0;  // over every case with the stage-wise f_Mat, W_min, ψ
  double threshold_velocity = 0;  // √(2 W_min), m/s
  std::vector<std::string> warnings;
};

/// Checks the cases (InputError naming the files and what would help) and runs the stages.
MasterCurveFit fit_master_curve(std::span<const ImpactCase> cases, const MasterCurveOptions& options);

}  // namespace dembreak::fit
