#include "fit/least_squares.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "core/errors.hpp"
#include "core/format.hpp"

namespace dembreak::fit {
namespace {

// GSL's default error handler aborts the process; library code must not (docs/architecture.md, "Conventions").
class GslHandlerOff {
 public:
  GslHandlerOff() : previous_(gsl_set_error_handler_off()) {}
  ~GslHandlerOff() { gsl_set_error_handler(previous_); }
  GslHandlerOff(const GslHandlerOff&) = delete;
  GslHandlerOff& operator=(const GslHandlerOff&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

struct Context {
  const LeastSquaresProblem* problem;
  std::vector<double> p, r, jac;
  std::exception_ptr error;
};

void copy_in(const gsl_vector* x, std::vector<double>& p) {
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = gsl_vector_get(x, j);
}

int residuals_cb(const gsl_vector* x, void* params, gsl_vector* f) {
  auto& c = *static_cast<Context*>(params);
  try {
    copy_in(x, c.p);
    c.problem->residuals(c.p, c.r);
    for (std::size_t i = 0; i < c.r.size(); ++i) gsl_vector_set(f, i, c.r[i]);
    return GSL_SUCCESS;
  } catch (...) {  // never let an exception unwind through C code
    c.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

int jacobian_cb(const gsl_vector* x, void* params, gsl_matrix* J) {
  auto& c = *static_cast<Context*>(params);
  try {
    copy_in(x, c.p);
    c.problem->jacobian(c.p, c.jac);
    const std::size_t np = c.p.size();
    for (std::size_t i = 0; i < J->size1; ++i)
      for (std::size_t j = 0; j < np; ++j) gsl_matrix_set(J, i, j, c.jac[i * np + j]);
    return GSL_SUCCESS;
  } catch (...) {
    c.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

struct WorkspaceFree {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct MatrixFree {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

}  // namespace

LeastSquaresResult solve_least_squares(const LeastSquaresProblem& problem, std::span<const double> start,
                                       const SolverOptions& options) {
  const std::size_t n = problem.residual_count, np = problem.parameter_count;
  if (np == 0 || start.size() != np)
    throw InputError("least squares: " + std::to_string(start.size()) + " start values for " + std::to_string(np) +
                     " parameters");
  if (n < np)
    throw InputError("least squares: " + std::to_string(n) + " residuals cannot determine " + std::to_string(np) +
                     " parameters");
  GslHandlerOff handler_off;

  Context ctx{&problem, std::vector<double>(np), std::vector<double>(n), std::vector<double>(n * np), nullptr};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals_cb;
  fdf.df = problem.jacobian ? jacobian_cb : nullptr;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = np;
  fdf.params = &ctx;

  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;  // Levenberg–Marquardt, no geodesic acceleration
  params.scale = gsl_multifit_nlinear_scale_more;
  params.solver = gsl_multifit_nlinear_solver_qr;

  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceFree> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, np));
  if (!w) throw RunError("least squares: cannot allocate the GSL workspace");
  std::vector<double> x0(start.begin(), start.end());
  gsl_vector_view x0v = gsl_vector_view_array(x0.data(), np);

  LeastSquaresResult out;
  int status = gsl_multifit_nlinear_init(&x0v.vector, &fdf, w.get());
  int info = 0;
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(options.max_iterations, options.xtol, options.gtol, options.ftol, nullptr,
                                         nullptr, &info, w.get());
  if (ctx.error) std::rethrow_exception(ctx.error);
  out.iterations = gsl_multifit_nlinear_niter(w.get());

  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  const gsl_matrix* J = gsl_multifit_nlinear_jac(w.get());
  out.parameters.resize(np);
  for (std::size_t j = 0; j < np; ++j) out.parameters[j] = gsl_vector_get(x, j);
  gsl_blas_ddot(f, f, &out.chi_squared);
  out.converged = status == GSL_SUCCESS;
  if (status == GSL_SUCCESS)
    out.status = info == 1 ? "small step" : info == 2 ? "small gradient" : "small change of the residuals";
  else if (status == GSL_EMAXITER && info == GSL_ENOPROG)  // the driver's code for "no step reduces the cost"
    out.status = "no progress from the start point";
  else if (status == GSL_EMAXITER)
    out.status = "no convergence in " + std::to_string(options.max_iterations) + " iterations";
  else
    out.status = gsl_strerror(status);

  // C = (JᵀJ)⁻¹ χ²/(n − p); GSL's QR with column pivoting leaves zero rows/columns for columns
  // that are linearly dependent on the others.
  out.degrees_of_freedom = n - np;
  std::unique_ptr<gsl_matrix, MatrixFree> cov(gsl_matrix_alloc(np, np));
  gsl_multifit_nlinear_covar(J, 0.0, cov.get());
  const double s2 = out.degrees_of_freedom > 0 ? out.chi_squared / static_cast<double>(out.degrees_of_freedom)
                                               : std::numeric_limits<double>::quiet_NaN();
  out.covariance.resize(np * np);
  out.standard_errors.resize(np);
  for (std::size_t j = 0; j < np; ++j) {
    for (std::size_t k = 0; k < np; ++k) out.covariance[j * np + k] = gsl_matrix_get(cov.get(), j, k) * s2;
    double column = 0;
    for (std::size_t i = 0; i < n; ++i) column = std::max(column, std::abs(gsl_matrix_get(J, i, j)));
    const double cjj = gsl_matrix_get(cov.get(), j, j);
    if (column == 0 || !(cjj > 0)) {
      out.rank_deficient = true;
      out.standard_errors[j] = std::numeric_limits<double>::infinity();
    } else {
      out.standard_errors[j] = std::sqrt(cjj * s2);
    }
  }
  return out;
}

double t_quantile(double level, std::size_t dof) {
  if (!(level > 0 && level < 1)) throw InputError("confidence level: must be in (0, 1), got " + num(level));
  if (dof == 0) return std::numeric_limits<double>::infinity();
  return gsl_cdf_tdist_Pinv(0.5 + 0.5 * level, static_cast<double>(dof));
}

}  // namespace dembreak::fit
