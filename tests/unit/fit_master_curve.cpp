// The two-stage master-curve fit (Wang, Ge & Chen 2022 §5.2) on synthetic cases made from the
// paper's parameters, with and without noise, against a brute-force search, and its refusals.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/rng.hpp"
#include "fit/master_curve.hpp"

using namespace dembreak;
using namespace dembreak::fit;

namespace {

const VogelPeukert truth{0.037, 102.5, 0.05, 1};
constexpr double kPsi = 0.27;

// The sweep of the paper (§3): v ∈ {10, 20, 30, 40, 60} m/s, θ ∈ {90, 75, 60, 45, 30}°, P exact
// from Eq. 26 at v_eq of Eq. 25 plus `sigma` N(0, 1) noise (unclipped).
std::string case_name(double v, double angle) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "v%g_a%g.json", v, angle);
  return buf;
}

std::vector<ImpactCase> sweep(double sigma = 0, Rng* rng = nullptr) {
  std::vector<ImpactCase> cases;
  for (double angle : {90.0, 75.0, 60.0, 45.0, 30.0})
    for (double v : {10.0, 20.0, 30.0, 40.0, 60.0}) {
      ImpactCase c;
      c.velocity = v;
      c.angle_deg = angle;
      c.breakage_ratio = breakage_probability(truth, specific_energy(v, angle, kPsi)) + (rng ? sigma * rng->normal() : 0.0);
      c.file = case_name(v, angle);
      cases.push_back(c);
    }
  return cases;
}

std::vector<ImpactCase> select(const std::vector<ImpactCase>& cases, bool normal) {
  std::vector<ImpactCase> out;
  for (const auto& c : cases)
    if (is_normal_impact(c) == normal) out.push_back(c);
  return out;
}

bool covers(const StageFit& s, const std::string& name, double value) {
  for (std::size_t j = 0; j < s.names.size(); ++j)
    if (s.names[j] == name) return s.ci_low[j] <= value && value <= s.ci_high[j];
  return false;
}

std::string input_error(const std::vector<ImpactCase>& cases, MasterCurveOptions o = {}) {
  try {
    fit_master_curve(cases, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FitMasterCurve, RecoversThePaperParametersWithoutNoise) {
  const auto cases = sweep();
  MasterCurveOptions o;
  o.joint = true;
  const auto fit = fit_master_curve(cases, o);
  EXPECT_NEAR(fit.model.f_mat, truth.f_mat, 1e-4 * truth.f_mat);
  EXPECT_NEAR(fit.model.w_min, truth.w_min, 1e-4 * truth.w_min);
  EXPECT_NEAR(fit.psi, kPsi, 1e-4 * kPsi);
  ASSERT_TRUE(fit.joint);
  EXPECT_NEAR(fit.joint->value("f_mat"), truth.f_mat, 1e-4 * truth.f_mat);
  EXPECT_NEAR(fit.joint->value("w_min"), truth.w_min, 1e-4 * truth.w_min);
  EXPECT_NEAR(fit.joint->value("psi"), kPsi, 1e-4 * kPsi);
  EXPECT_NEAR(fit.threshold_velocity, std::sqrt(2 * truth.w_min), 1e-4 * 14.3);
  EXPECT_NEAR(fit.r_squared_master, 1.0, 1e-12);
  EXPECT_EQ(fit.normal.cases, 5u);
  EXPECT_EQ(fit.normal.degrees_of_freedom, 3u);
  ASSERT_TRUE(fit.oblique);
  EXPECT_EQ(fit.oblique->degrees_of_freedom, 19u);
  EXPECT_LT(fit.normal.iterations, 100u);
}

TEST(FitMasterCurve, NinetyFivePercentIntervalsCoverTheTruth) {
  // 200 noisy sweeps (σ = 0.02): the linearised 95 % intervals b ± t_{0.975, n−p} se with
  // se² = (JᵀJ)⁻¹ χ²/(n − p) must contain the true value in ≥ 90 % of them. With 5 normal cases
  // (3 degrees of freedom) Eq. 26 is visibly nonlinear in W_min: over 5000 sweeps these intervals
  // cover 93.5 % (f_Mat) and 91.6 % (W_min), ψ (20 cases) 95.7 % (12 × 200), so 90 % is the bar the
  // method meets, not a loose one. An interval that is too wide (e.g. an unscaled covariance)
  // covers nearly always: more than 198 of 200 has probability < 0.3 % at 96 % coverage. ψ is
  // fitted with the true stage-1 values, as its interval assumes them known.
  Rng rng(20220501);
  int f_in = 0, w_in = 0, psi_in = 0;
  const int reps = 200;
  for (int r = 0; r < reps; ++r) {
    const auto cases = sweep(0.02, &rng);
    const auto normal = fit_normal_impacts(select(cases, true), truth.size, truth.impact_number);
    f_in += covers(normal, "f_mat", truth.f_mat);
    w_in += covers(normal, "w_min", truth.w_min);
    psi_in += covers(fit_psi(select(cases, false), truth), "psi", kPsi);
  }
  std::printf("coverage of 95 %% intervals in %d noisy sweeps: f_Mat %d, W_min %d, psi %d\n", reps, f_in, w_in, psi_in);
  EXPECT_GE(f_in, 180);
  EXPECT_GE(w_in, 180);
  EXPECT_GE(psi_in, 180);
  EXPECT_LE(f_in, 198);
  EXPECT_LE(w_in, 198);
  EXPECT_LE(psi_in, 198);
}

TEST(FitMasterCurve, StageOneFindsTheBruteForceMinimumAcrossKinks) {
  // DEM-like normal data with exact zeros below the threshold: the least-squares surface has kinks
  // where W_min crosses a case energy. The minimum over a fine W_min grid (each with its best
  // f_Mat by golden-section search on a log scale) bounds the fit from above.
  std::vector<ImpactCase> normal;
  const double v[] = {10, 15, 20, 25, 30, 40, 60}, p[] = {0.0, 0.0, 0.21, 0.33, 0.52, 0.70, 0.97};
  for (int i = 0; i < 7; ++i) normal.push_back({v[i], 90.0, p[i], std::nullopt, case_name(v[i], 90)});
  const auto fit = fit_normal_impacts(normal, 0.05, 1);
  auto chi = [&](double f, double w) { return chi_squared(normal, VogelPeukert{f, w, 0.05, 1}, 0.0); };
  const double fit_chi = chi(fit.value("f_mat"), fit.value("w_min"));
  EXPECT_NEAR(fit_chi, fit.chi_squared, 1e-12);
  double grid_chi = 1e300, grid_w = 0;
  for (double w = 0; w <= 300; w += 0.05) {
    double a = std::log(1e-4), b = std::log(1.0);  // golden section on ln f_Mat
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 80; ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (chi(std::exp(c), w) < chi(std::exp(d), w))
        b = d;
      else
        a = c;
    }
    const double best = chi(std::exp(0.5 * (a + b)), w);
    if (best < grid_chi) grid_chi = best, grid_w = w;
  }
  EXPECT_LE(fit_chi, grid_chi * (1 + 1e-9));
  EXPECT_NEAR(fit.value("w_min"), grid_w, 0.1);  // grid step 0.05
}

TEST(FitMasterCurve, FixedPsiSkipsStageTwo) {
  MasterCurveOptions o;
  o.fixed_psi = 0.5;
  const auto fit = fit_master_curve(sweep(), o);
  EXPECT_TRUE(fit.psi_fixed);
  EXPECT_FALSE(fit.oblique);
  EXPECT_EQ(fit.psi, 0.5);
  EXPECT_NEAR(fit.model.w_min, truth.w_min, 1e-4 * truth.w_min);  // stage 1 does not see ψ
  EXPECT_LT(fit.r_squared_master, 1.0 - 1e-6);                     // the wrong ψ shows in R²
}

TEST(FitMasterCurve, SizeAndImpactNumberOnlyScaleFMat) {
  // Only f_Mat x k is identifiable (docs/physics.md, "Master curve"): doubling x halves f_Mat, W_min unchanged.
  MasterCurveOptions o;
  o.size = 0.1;
  const auto fit = fit_master_curve(sweep(), o);
  EXPECT_NEAR(fit.model.f_mat, truth.f_mat / 2, 1e-4 * truth.f_mat);
  EXPECT_NEAR(fit.model.w_min, truth.w_min, 1e-4 * truth.w_min);
}

TEST(FitMasterCurve, RefusesDataThatCannotDetermineTheCurve) {
  auto cases = sweep();
  for (auto& c : cases) c.breakage_ratio = 0;
  EXPECT_NE(input_error(cases).find("all 25 breakage ratios are 0"), std::string::npos) << input_error(cases);
  for (auto& c : cases) c.breakage_ratio = 1;
  EXPECT_NE(input_error(cases).find("all 25 breakage ratios are 1"), std::string::npos);

  cases = sweep();
  for (auto& c : cases)
    if (is_normal_impact(c) && c.velocity < 60) c.breakage_ratio = 0;  // one normal case broke
  EXPECT_NE(input_error(cases).find("fewer than two normal-impact cases (angle_deg = 90) with breakage_ratio > 0: got 1"),
            std::string::npos)
      << input_error(cases);

  cases = sweep();
  for (auto& c : cases)
    if (is_normal_impact(c) && c.breakage_ratio > 0) c.breakage_ratio = 1;
  EXPECT_NE(input_error(cases).find("breakage_ratio 1"), std::string::npos) << input_error(cases);

  // Only one normal speed with 0 < P < 1, the others at 1 exactly (all debris): two parameters,
  // one equation. (The tiny body did this at 10, 20 and 40 m/s; the fit drifted unconverged.)
  cases = sweep();
  double slowest_partial = 1e9;
  for (const auto& c : cases)
    if (is_normal_impact(c) && c.breakage_ratio > 0 && c.breakage_ratio < 1) slowest_partial = std::min(slowest_partial, c.velocity);
  for (auto& c : cases)
    if (is_normal_impact(c) && c.velocity > slowest_partial) c.breakage_ratio = 1;
  EXPECT_NE(input_error(cases).find("0 < breakage_ratio < 1 at only one speed"), std::string::npos) << input_error(cases);

  cases = select(sweep(), true);
  EXPECT_NE(input_error(cases).find("fix psi instead of fitting it"), std::string::npos) << input_error(cases);
  MasterCurveOptions fixed;
  fixed.fixed_psi = 0.27;
  EXPECT_EQ(input_error(cases, fixed), "");  // normal impacts alone are fine with ψ given

  cases = sweep();
  cases[3].breakage_ratio = std::nan("");
  EXPECT_EQ(input_error(cases), cases[3].file + ": breakage_ratio: must be finite, got nan");
}

TEST(FitMasterCurve, ANonConvergingFitIsARunError) {
  MasterCurveOptions o;
  o.solver.max_iterations = 1;
  try {
    fit_master_curve(sweep(), o);
    FAIL() << "expected a RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
    // The advice names the knob, not a command-line option (the library knows none).
    EXPECT_NE(std::string(e.what()).find("raise the solver's iteration limit"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}
