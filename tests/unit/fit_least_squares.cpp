// The GSL least-squares wrapper against NIST StRD nonlinear regression problems with certified
// values (https://www.itl.nist.gov/div898/strd/nls/nls_main.shtml, public domain): Misra1a (lower
// difficulty) and Thurber (higher), from both of NIST's start points.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "fit/least_squares.hpp"

using namespace dembreak::fit;

namespace {

struct Nist {
  std::vector<double> x, y, start1, start2, certified, certified_se;
  double rss;
  std::size_t dof;
};

// Misra1a: y = b1 (1 − exp(−b2 x)), 14 observations.
const Nist misra1a{
    {77.6, 114.9, 141.1, 190.8, 239.9, 289.0, 332.8, 378.4, 434.8, 477.3, 536.8, 593.1, 689.1, 760.0},
    {10.07, 14.73, 17.94, 23.93, 29.61, 35.18, 40.02, 44.82, 50.76, 55.05, 61.01, 66.40, 75.47, 81.78},
    {500, 1e-4},
    {250, 5e-4},
    {2.3894212918E+02, 5.5015643181E-04},
    {2.7070075241E+00, 7.2668688436E-06},
    1.2455138894E-01,
    12};

// Thurber: y = (b1 + b2 x + b3 x² + b4 x³) / (1 + b5 x + b6 x² + b7 x³), 37 observations.
const Nist thurber{
    {-3.067, -2.981, -2.921, -2.912, -2.840, -2.797, -2.702, -2.699, -2.633, -2.481, -2.363, -2.322, -1.501,
     -1.460, -1.274, -1.212, -1.100, -1.046, -0.915, -0.714, -0.566, -0.545, -0.400, -0.309, -0.109, -0.103,
     0.010,  0.119,  0.377,  0.790,  0.963,  1.006,  1.115,  1.572,  1.841,  2.047,  2.200},
    {80.574,   84.248,   87.264,   87.195,   89.076,   89.608,   89.868,   90.101,   92.405,   95.854,
     100.696,  101.060,  401.672,  390.724,  567.534,  635.316,  733.054,  759.087,  894.206,  990.785,
     1090.109, 1080.914, 1122.643, 1178.351, 1260.531, 1273.514, 1288.339, 1327.543, 1353.863, 1414.509,
     1425.208, 1421.384, 1442.962, 1464.350, 1468.705, 1447.894, 1457.628},
    {1000, 1000, 400, 40, 0.7, 0.3, 0.03},
    {1300, 1500, 500, 75, 1, 0.4, 0.05},
    {1.2881396800E+03, 1.4910792535E+03, 5.8323836877E+02, 7.5416644291E+01, 9.6629502864E-01, 3.9797285797E-01,
     4.9727297349E-02},
    {4.6647963344E+00, 3.9571156086E+01, 2.8698696102E+01, 5.5675370270E+00, 3.1333340687E-02, 1.4984928198E-02,
     6.5842344623E-03},
    5.6427082397E+03,
    30};

LeastSquaresProblem misra1a_problem(bool analytic) {
  LeastSquaresProblem p;
  p.residual_count = misra1a.x.size();
  p.parameter_count = 2;
  p.residuals = [](std::span<const double> b, std::span<double> r) {
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = b[0] * (1 - std::exp(-b[1] * misra1a.x[i])) - misra1a.y[i];
  };
  if (analytic)
    p.jacobian = [](std::span<const double> b, std::span<double> J) {
      for (std::size_t i = 0; i < misra1a.x.size(); ++i) {
        const double e = std::exp(-b[1] * misra1a.x[i]);
        J[2 * i] = 1 - e;
        J[2 * i + 1] = b[0] * misra1a.x[i] * e;
      }
    };
  return p;
}

LeastSquaresProblem thurber_problem() {
  LeastSquaresProblem p;
  p.residual_count = thurber.x.size();
  p.parameter_count = 7;
  p.residuals = [](std::span<const double> b, std::span<double> r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double x = thurber.x[i];
      r[i] = (b[0] + x * (b[1] + x * (b[2] + x * b[3]))) / (1 + x * (b[4] + x * (b[5] + x * b[6]))) - thurber.y[i];
    }
  };
  p.jacobian = [](std::span<const double> b, std::span<double> J) {
    for (std::size_t i = 0; i < thurber.x.size(); ++i) {
      const double x = thurber.x[i], x2 = x * x, x3 = x2 * x;
      const double num = b[0] + b[1] * x + b[2] * x2 + b[3] * x3, den = 1 + b[4] * x + b[5] * x2 + b[6] * x3;
      const double row[7] = {1 / den, x / den, x2 / den, x3 / den, -x * num / (den * den), -x2 * num / (den * den),
                             -x3 * num / (den * den)};
      for (int j = 0; j < 7; ++j) J[7 * i + j] = row[j];
    }
  };
  return p;
}

// Certified values have 11 significant digits. In double precision χ² is flat near the optimum:
// moving b_j by δ changes χ² by about (δ/se_j)² s², invisible below ε χ² = ε s² dof, so b_j is
// only determined to about se_j √(ε dof) ≈ 1e-7 se_j (Thurber start 1 stops 2.4e-7 se from the
// certified b3, b4, b7 where no step lowers χ²). Parameters are checked to 1e-6 se_j (tighter than
// NIST's 6-digit pass for every parameter here), χ² to 1e-9 relative, standard errors to 1e-6.
void expect_certified(const LeastSquaresResult& r, const Nist& d, const char* what) {
  ASSERT_TRUE(r.converged) << what << ": " << r.status;
  EXPECT_FALSE(r.rank_deficient) << what;
  EXPECT_EQ(r.degrees_of_freedom, d.dof) << what;
  EXPECT_NEAR(r.chi_squared, d.rss, 1e-9 * d.rss) << what;
  for (std::size_t j = 0; j < d.certified.size(); ++j) {
    EXPECT_NEAR(r.parameters[j], d.certified[j], 1e-6 * d.certified_se[j]) << what << " b" << j + 1;
    EXPECT_NEAR(r.standard_errors[j], d.certified_se[j], 1e-6 * d.certified_se[j]) << what << " se(b" << j + 1 << ")";
  }
  EXPECT_LT(r.iterations, 200u) << what;
}

}  // namespace

TEST(FitLeastSquares, Misra1aCertifiedFromBothStarts) {
  expect_certified(solve_least_squares(misra1a_problem(true), misra1a.start1), misra1a, "Misra1a start 1");
  expect_certified(solve_least_squares(misra1a_problem(true), misra1a.start2), misra1a, "Misra1a start 2");
}

TEST(FitLeastSquares, Misra1aWithFiniteDifferenceJacobian) {
  // GSL's forward differences (step √ε relative) perturb J by ~1e-8: the optimum is unaffected
  // (same residuals), the covariance carries the error of J.
  const auto r = solve_least_squares(misra1a_problem(false), misra1a.start1);
  ASSERT_TRUE(r.converged) << r.status;
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(r.parameters[j], misra1a.certified[j], 1e-7 * misra1a.certified[j]);
    EXPECT_NEAR(r.standard_errors[j], misra1a.certified_se[j], 1e-4 * misra1a.certified_se[j]);
  }
}

TEST(FitLeastSquares, ThurberCertifiedFromBothStarts) {
  expect_certified(solve_least_squares(thurber_problem(), thurber.start1), thurber, "Thurber start 1");
  expect_certified(solve_least_squares(thurber_problem(), thurber.start2), thurber, "Thurber start 2");
}

TEST(FitLeastSquares, IterationLimitIsReportedNotHidden) {
  SolverOptions one;
  one.max_iterations = 1;
  const auto r = solve_least_squares(thurber_problem(), thurber.start1, one);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, "no convergence in 1 iterations");
}

TEST(FitLeastSquares, ParameterTheDataDoNotSeeHasInfiniteError) {
  // y = b1 x + 0·b2: b2's Jacobian column is zero; b1 is the ordinary least-squares slope.
  const std::vector<double> x{1, 2, 3, 4}, y{1.1, 1.9, 3.2, 3.9};
  LeastSquaresProblem p;
  p.residual_count = 4;
  p.parameter_count = 2;
  p.residuals = [&](std::span<const double> b, std::span<double> r) {
    for (std::size_t i = 0; i < 4; ++i) r[i] = b[0] * x[i] - y[i];
  };
  p.jacobian = [&](std::span<const double>, std::span<double> J) {
    for (std::size_t i = 0; i < 4; ++i) J[2 * i] = x[i], J[2 * i + 1] = 0;
  };
  const auto r = solve_least_squares(p, std::vector<double>{0.5, 3.0});
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < 4; ++i) sxy += x[i] * y[i], sxx += x[i] * x[i];
  EXPECT_NEAR(r.parameters[0], sxy / sxx, 1e-12);
  EXPECT_TRUE(r.rank_deficient);
  EXPECT_TRUE(std::isinf(r.standard_errors[1]));
  EXPECT_TRUE(std::isfinite(r.standard_errors[0]));
}

TEST(FitLeastSquares, StudentQuantilesMatchTables) {
  // Two-sided 95 % points of Student's t (e.g. Abramowitz & Stegun Table 26.10).
  EXPECT_NEAR(t_quantile(0.95, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(t_quantile(0.95, 3), 3.182446305, 1e-8);
  EXPECT_NEAR(t_quantile(0.95, 19), 2.093024054, 1e-8);
  EXPECT_NEAR(t_quantile(0.95, 100000), 1.959963985, 1e-4);  // → the normal quantile
}
