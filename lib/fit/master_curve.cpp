#include "fit/master_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "core/format.hpp"

namespace dembreak::fit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Which of (f_Mat, W_min, ψ) a problem fits; the others stay at their base values.
struct Free {
  bool f_mat, w_min, psi;
  std::size_t count() const { return std::size_t{f_mat} + std::size_t{w_min} + std::size_t{psi}; }
};

struct Point {
  VogelPeukert model;
  double psi;
};

Point unpack(std::span<const double> p, const Point& base, Free free) {
  Point q = base;
  std::size_t j = 0;
  if (free.f_mat) q.model.f_mat = p[j++];
  if (free.w_min) q.model.w_min = p[j++];
  if (free.psi) q.psi = p[j++];
  return q;
}

// Residuals r_i = P(W_i) − P_i of Eq. 26 at W_i = v_eq,i²/2 (Eq. 25), with the analytic Jacobian.
LeastSquaresProblem problem_for(std::span<const ImpactCase> cases, const Point& base, Free free) {
  LeastSquaresProblem prob;
  prob.residual_count = cases.size();
  prob.parameter_count = free.count();
  prob.residuals = [cases, base, free](std::span<const double> p, std::span<double> r) {
    const Point q = unpack(p, base, free);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto& c = cases[i];
      r[i] = breakage_probability(q.model, specific_energy(c.velocity, c.angle_deg, q.psi)) - c.breakage_ratio;
    }
  };
  prob.jacobian = [cases, base, free](std::span<const double> p, std::span<double> J) {
    const Point q = unpack(p, base, free);
    const std::size_t np = free.count();
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto& c = cases[i];
      const auto g = breakage_probability_gradient(q.model, specific_energy(c.velocity, c.angle_deg, q.psi));
      std::size_t j = 0;
      if (free.f_mat) J[i * np + j++] = g.d_f_mat;
      if (free.w_min) J[i * np + j++] = g.d_w_min;
      if (free.psi) J[i * np + j++] = g.d_energy * specific_energy_d_psi(c.velocity, c.angle_deg, q.psi);
    }
  };
  return prob;
}

StageFit to_stage(std::vector<std::string> names, const LeastSquaresResult& r, std::span<const ImpactCase> cases,
                  const Point& best, std::size_t starts) {
  StageFit s;
  s.names = std::move(names);
  s.values = r.parameters;
  s.standard_errors = r.standard_errors;
  const double t = t_quantile(0.95, r.degrees_of_freedom);
  for (std::size_t j = 0; j < s.values.size(); ++j) {
    s.ci_low.push_back(s.values[j] - t * s.standard_errors[j]);
    s.ci_high.push_back(s.values[j] + t * s.standard_errors[j]);
  }
  s.chi_squared = r.chi_squared;
  s.cases = cases.size();
  s.degrees_of_freedom = r.degrees_of_freedom;
  s.iterations = r.iterations;
  s.starts = starts;
  s.r_squared = r_squared(cases, best.model, best.psi);
  s.status = r.status;
  return s;
}

std::string file_list(std::span<const ImpactCase> cases, std::size_t max = 4) {
  std::string out;
  for (std::size_t i = 0; i < cases.size() && i < max; ++i) out += (i ? ", " : "") + cases[i].file;
  if (cases.size() > max) out += ", … (" + std::to_string(cases.size()) + " files)";
  return out;
}

// f_Mat from the log-linear form of Eq. 26, −ln(1 − P) = f_Mat x k (W − W_min), a least-squares
// line through the origin over the cases above w_min with 0 < P (P clipped below 1).
double log_linear_f_mat(std::span<const ImpactCase> normal, double w_min, double xk) {
  double sxy = 0, sxx = 0, w_max = w_min;
  for (const auto& c : normal) {
    const double d = 0.5 * c.velocity * c.velocity - w_min;
    w_max = std::max(w_max, w_min + d);
    if (d <= 0 || c.breakage_ratio <= 0) continue;
    const double y = -std::log1p(-std::min(c.breakage_ratio, 0.999));
    sxy += d * y;
    sxx += d * d;
  }
  if (sxx > 0 && sxy > 0) return sxy / sxx / xk;
  return 1.0 / (xk * std::max(w_max - w_min, 1.0));  // P = 1 − 1/e at the fastest case
}

}  // namespace

bool is_normal_impact(const ImpactCase& c) { return std::abs(c.angle_deg - 90.0) <= 1e-9; }

double StageFit::value(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return values[j];
  throw RunError("fit stage has no parameter " + name);
}
double StageFit::standard_error(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return standard_errors[j];
  throw RunError("fit stage has no parameter " + name);
}

double chi_squared(std::span<const ImpactCase> cases, const VogelPeukert& model, double psi) {
  double s = 0;
  for (const auto& c : cases) {
    const double r = breakage_probability(model, specific_energy(c.velocity, c.angle_deg, psi)) - c.breakage_ratio;
    s += r * r;
  }
  return s;
}

double r_squared(std::span<const ImpactCase> cases, const VogelPeukert& model, double psi) {
  if (cases.empty()) return kNaN;
  double mean = 0;
  for (const auto& c : cases) mean += c.breakage_ratio;
  mean /= static_cast<double>(cases.size());
  double tot = 0;
  for (const auto& c : cases) tot += (c.breakage_ratio - mean) * (c.breakage_ratio - mean);
  return tot > 0 ? 1.0 - chi_squared(cases, model, psi) / tot : kNaN;
}

StageFit fit_normal_impacts(std::span<const ImpactCase> normal, double size, double impact_number,
                            const SolverOptions& solver) {
  std::vector<double> energies;  // ½v² of the normal cases, sorted, distinct
  double w_start = std::numeric_limits<double>::infinity();
  std::size_t broken = 0, partial = 0;
  std::vector<double> partial_energies;  // of the normal impacts with 0 < P < 1
  for (const auto& c : normal) {
    const double w = 0.5 * c.velocity * c.velocity;
    energies.push_back(w);
    if (c.breakage_ratio > 0) {
      ++broken;
      w_start = std::min(w_start, w);
      if (c.breakage_ratio < 1) {
        ++partial;
        if (std::find(partial_energies.begin(), partial_energies.end(), w) == partial_energies.end())
          partial_energies.push_back(w);
      }
    }
  }
  if (broken < 2)
    throw InputError("fewer than two normal-impact cases (angle_deg = 90) with breakage_ratio > 0: got " +
                     std::to_string(broken) + " of " + std::to_string(normal.size()) + " (" + file_list(normal) +
                     "); f_Mat and W_min need at least two normal impacts above the threshold: add faster ones");
  if (partial == 0)
    throw InputError("every normal-impact case with breakage has breakage_ratio 1 (" + file_list(normal) +
                     "): Eq. 26 saturates and f_Mat is not determined; add normal impacts between the threshold "
                     "and full breakage");
  // P = 1 only bounds Eq. 26 (f_Mat x k (W − W_min) large enough), and P = 0 bounds W_min: the two
  // parameters need two energies with 0 < P < 1, else the least squares drifts to f_Mat → ∞.
  if (partial_energies.size() < 2)
    throw InputError("normal-impact cases with 0 < breakage_ratio < 1 at only one speed (" + file_list(normal) +
                     "): f_Mat and W_min need two speeds between the threshold and full breakage (a breakage "
                     "ratio of 1 or 0 only bounds them); add normal impacts there");
  if (normal.size() < 3)
    throw InputError("only " + std::to_string(normal.size()) + " normal-impact cases (" + file_list(normal) +
                     "): fitting f_Mat and W_min with standard errors needs at least 3");
  std::sort(energies.begin(), energies.end());
  energies.erase(std::unique(energies.begin(), energies.end()), energies.end());

  // The kinks of Eq. 26 sit where W_min crosses a case energy; between two neighbouring energies
  // the residuals are smooth. Start in each gap below the default start, too, so that a step that
  // stalls on a kink cannot hide a lower minimum (docs/tools/fit-master-curve.md).
  std::vector<double> w_starts{w_start};
  double lower = 0;
  for (double w : energies) {
    if (w >= w_start) break;
    w_starts.push_back(0.5 * (lower + w));
    lower = w;
  }
  if (lower > 0) w_starts.push_back(0.5 * (lower + w_start));

  const double xk = size * impact_number;
  const Free free{true, true, false};
  std::optional<LeastSquaresResult> best, first;
  Point best_point{};
  for (double w0 : w_starts) {
    const Point base{VogelPeukert{log_linear_f_mat(normal, w0, xk), w0, size, impact_number}, 0.0};
    const std::vector<double> start{base.model.f_mat, base.model.w_min};
    auto r = solve_least_squares(problem_for(normal, base, free), start, solver);
    if (!first) first = r;
    if (r.converged && (!best || r.chi_squared < best->chi_squared * (1 - 1e-12))) {
      best = r;
      best_point = unpack(r.parameters, base, free);
    }
  }
  if (!best)
    throw RunError("stage 1 (f_Mat, W_min on " + std::to_string(normal.size()) +
                   " normal impacts) did not converge from any of " + std::to_string(w_starts.size()) +
                   " starts (from the default start W_min = " + num(w_start) + " J/kg: " + first->status +
                   "); raise the solver's iteration limit, or check the breakage ratios of " + file_list(normal));
  return to_stage({"f_mat", "w_min"}, *best, normal, best_point, w_starts.size());
}

StageFit fit_psi(std::span<const ImpactCase> oblique, const VogelPeukert& model, const SolverOptions& solver) {
  const Point base{model, 0.0};
  double psi0 = 0, chi0 = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 500; ++i) {  // ψ ∈ [0, 5] in steps of 0.01
    const double psi = 0.01 * i;
    const double chi = chi_squared(oblique, model, psi);
    if (chi < chi0) chi0 = chi, psi0 = psi;
  }
  const std::vector<double> start{std::max(psi0, 0.01)};  // ∂P/∂ψ vanishes at ψ = 0
  const Free free{false, false, true};
  auto r = solve_least_squares(problem_for(oblique, base, free), start, solver);
  if (!r.converged)
    throw RunError("stage 2 (psi on " + std::to_string(oblique.size()) + " oblique impacts) did not converge from psi = " +
                   num(start[0]) + ": " + r.status + "; raise the solver's iteration limit, or fix psi instead of fitting it");
  r.parameters[0] = std::abs(r.parameters[0]);  // ψ enters as ψ²
  return to_stage({"psi"}, r, oblique, unpack(r.parameters, base, free), 1);
}

StageFit fit_joint(std::span<const ImpactCase> cases, const VogelPeukert& start, double psi_start,
                   std::optional<double> fixed_psi, const SolverOptions& solver) {
  const Point base{start, fixed_psi.value_or(psi_start)};
  const Free free{true, true, !fixed_psi};
  std::vector<double> p0{start.f_mat, start.w_min};
  if (free.psi) p0.push_back(std::max(psi_start, 0.01));
  auto r = solve_least_squares(problem_for(cases, base, free), p0, solver);
  if (!r.converged)
    throw RunError("joint fit (f_Mat, W_min" + std::string(free.psi ? ", psi" : "") + " on " +
                   std::to_string(cases.size()) + " impacts) did not converge from the stage-wise values: " + r.status +
                   "; raise the solver's iteration limit, or fit the two stages separately");
  std::vector<std::string> names{"f_mat", "w_min"};
  if (free.psi) {
    names.push_back("psi");
    r.parameters[2] = std::abs(r.parameters[2]);
  }
  return to_stage(names, r, cases, unpack(r.parameters, base, free), 1);
}

MasterCurveFit fit_master_curve(std::span<const ImpactCase> cases, const MasterCurveOptions& options) {
  if (cases.empty()) throw InputError("no psd.json files given: pass one per impact case (normal and oblique)");
  if (!(options.size > 0 && std::isfinite(options.size)))
    throw InputError("particle size x: must be > 0, got " + num(options.size));
  if (!(options.impact_number >= 1 && std::isfinite(options.impact_number)))
    throw InputError("impact number k: must be >= 1, got " + num(options.impact_number));
  if (options.fixed_psi && !(std::isfinite(*options.fixed_psi) && *options.fixed_psi >= 0))
    throw ParameterError("fixed_psi", "must be a finite number >= 0, got " + num(*options.fixed_psi));
  std::size_t zeros = 0, ones = 0;
  std::vector<ImpactCase> normal, oblique;
  for (const auto& c : cases) {
    if (!std::isfinite(c.velocity) || !(c.velocity > 0))
      throw InputError(c.file + ": velocity: must be a finite number > 0, got " + num(c.velocity));
    if (!(c.angle_deg > 0 && c.angle_deg <= 90))
      throw InputError(c.file + ": angle_deg: must be in (0, 90], got " + num(c.angle_deg));
    if (!std::isfinite(c.breakage_ratio))
      throw InputError(c.file + ": breakage_ratio: must be finite, got " + num(c.breakage_ratio));
    zeros += c.breakage_ratio <= 0;
    ones += c.breakage_ratio >= 1;
    (is_normal_impact(c) ? normal : oblique).push_back(c);
  }
  if (zeros == cases.size())
    throw InputError("all " + std::to_string(cases.size()) + " breakage ratios are 0 (" + file_list(cases) +
                     "): nothing broke, so Eq. 26 is not determined; add faster impacts or raise analysis.debris_cut");
  if (ones == cases.size())
    throw InputError("all " + std::to_string(cases.size()) + " breakage ratios are 1 (" + file_list(cases) +
                     "): everything broke, so Eq. 26 is not determined; add slower impacts or lower analysis.debris_cut");
  if (!options.fixed_psi) {
    std::size_t oblique_broken = 0;
    for (const auto& c : oblique) oblique_broken += c.breakage_ratio > 0;
    if (oblique.size() < 2 || oblique_broken == 0)
      throw InputError(std::to_string(oblique.size()) + " oblique cases (angle_deg < 90), " +
                       std::to_string(oblique_broken) +
                       " with breakage_ratio > 0: psi needs at least two oblique cases and one that broke; add "
                       "oblique impacts or fix psi instead of fitting it");
  }

  MasterCurveFit out;
  out.normal = fit_normal_impacts(normal, options.size, options.impact_number, options.solver);
  out.model = VogelPeukert{out.normal.value("f_mat"), out.normal.value("w_min"), options.size, options.impact_number};
  if (options.fixed_psi) {
    out.psi = *options.fixed_psi;
    out.psi_fixed = true;
  } else {
    out.oblique = fit_psi(oblique, out.model, options.solver);
    out.psi = out.oblique->value("psi");
  }
  out.r_squared_master = r_squared(cases, out.model, out.psi);
  out.threshold_velocity = std::sqrt(2.0 * std::max(out.model.w_min, 0.0));
  if (options.joint) out.joint = fit_joint(cases, out.model, out.psi, options.fixed_psi, options.solver);

  if (!(out.model.f_mat > 0)) out.warnings.push_back("f_mat = " + num(out.model.f_mat) + " is not > 0: P does not grow with energy");
  if (out.model.w_min < 0) out.warnings.push_back("w_min = " + num(out.model.w_min) + " J/kg is below 0: breakage without impact");
  for (const auto& c : normal)
    if (std::abs(0.5 * c.velocity * c.velocity - out.model.w_min) <= 1e-6 * std::max(1.0, std::abs(out.model.w_min)))
      out.warnings.push_back("w_min sits on the kink at the case " + c.file + " (v = " + num(c.velocity) +
                             " m/s): its standard error is one-sided; more normal impacts near the threshold would help");
  for (const StageFit* s : {&out.normal, out.oblique ? &*out.oblique : nullptr, out.joint ? &*out.joint : nullptr})
    if (s)
      for (std::size_t j = 0; j < s->names.size(); ++j)
        if (!std::isfinite(s->standard_errors[j]))
          out.warnings.push_back(s->names[j] + ": the cases do not determine a standard error (the Jacobian column vanishes" +
                                 std::string(s->names[j] == "psi" ? ", e.g. at psi = 0 where it enters as psi²)" : ")"));
  return out;
}

}  // namespace dembreak::fit
