#pragma once
// A small wrapper over GSL's nonlinear least squares (gsl_multifit_nlinear, trust region with
// Levenberg–Marquardt steps, no geodesic acceleration, Moré scaling): minimise ½ Σ r_i(p)².
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace dembreak::fit {

struct LeastSquaresProblem {
  std::size_t residual_count = 0;
  std::size_t parameter_count = 0;
  /// r(p): fills `r` (residual_count values) for parameters `p`.
  std::function<void(std::span<const double> p, std::span<double> r)> residuals;
  /// ∂r_i/∂p_j, row-major residual_count × parameter_count. Empty: GSL's forward differences.
  std::function<void(std::span<const double> p, std::span<double> jacobian)> jacobian;
};

struct SolverOptions {
  std::size_t max_iterations = 200;
  double xtol = 1e-12;  // relative step size test
  double gtol = 1e-12;  // scaled gradient test
  double ftol = 0.0;    // relative change of the residual norm (0: off)
};

struct LeastSquaresResult {
  std::vector<double> parameters;
  /// √(C_jj) with C = (JᵀJ)⁻¹ χ²/(n − p), J at the optimum; +inf for a parameter the data do not
  /// determine (a zero or linearly dependent column of J); NaN when n ≤ p.
  std::vector<double> standard_errors;
  std::vector<double> covariance;  // C, row-major p × p
  double chi_squared = 0;          // Σ r_i² at the optimum
  std::size_t degrees_of_freedom = 0;  // n − p (0 when n ≤ p)
  std::size_t iterations = 0;
  bool converged = false;
  bool rank_deficient = false;
  std::string status;  // "small step", "small gradient", "small change of the residuals", or why it stopped
};

/// Solves from `start`. Never throws for a fit that does not converge: see `converged`/`status`.
LeastSquaresResult solve_least_squares(const LeastSquaresProblem& problem, std::span<const double> start,
                                       const SolverOptions& options = {});

/// Two-sided Student-t quantile t_{1−(1−level)/2, dof} (gsl_cdf_tdist_Pinv), e.g. level 0.95.
double t_quantile(double level, std::size_t dof);

}  // namespace dembreak::fit
