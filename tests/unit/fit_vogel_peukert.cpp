// The Vogel–Peukert model (Eq. 26) and the equivalent velocity (Eq. 25) against the paper's
// numbers and independent forms of the same equations.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fit/vogel_peukert.hpp"

using namespace dembreak::fit;

namespace {
const VogelPeukert paper{0.037, 102.5, 0.05, 1};  // §5.2: f_Mat, W_m,min, x = 50 mm, k = 1
}

TEST(FitVogelPeukert, PaperPredictionsToThePrintedDigits) {
  // Wang, Ge & Chen (2022) Fig. 20: P(20) = 0.165, P(40) = 0.725, P(60) = 0.957 at
  // W = v²/2; printed to 3 decimals, so equal to within half a unit of the last digit.
  EXPECT_NEAR(breakage_probability(paper, 0.5 * 20 * 20), 0.165, 0.0005);
  EXPECT_NEAR(breakage_probability(paper, 0.5 * 40 * 40), 0.725, 0.0005);
  EXPECT_NEAR(breakage_probability(paper, 0.5 * 60 * 60), 0.957, 0.0005);
  // 10 m/s (W = 50 J/kg) is below W_min: no breakage.
  EXPECT_EQ(breakage_probability(paper, 50.0), 0.0);
  EXPECT_EQ(breakage_probability(paper, paper.w_min), 0.0);
}

TEST(FitVogelPeukert, ThresholdVelocityIsWhereBreakageStarts) {
  const double v_th = std::sqrt(2 * paper.w_min);  // 14.318 m/s
  EXPECT_NEAR(v_th, 14.3178, 1e-4);
  EXPECT_EQ(breakage_probability(paper, 0.5 * std::pow(v_th * (1 - 1e-9), 2)), 0.0);
  EXPECT_GT(breakage_probability(paper, 0.5 * std::pow(v_th * (1 + 1e-6), 2)), 0.0);
}

TEST(FitVogelPeukert, EquivalentVelocityMatchesEq24WithEq21) {
  // Eq. 24 with v_n = v sinθ (Eq. 19) and the effective tangential velocity v_te = μ v sinθ cosθ
  // (Eq. 21), βμ = ψ: v_eq = √(v_n² + β² v_te²).
  const double v = 40, psi = 0.27, mu = 0.35, beta = psi / mu;
  for (double deg : {90.0, 75.0, 60.0, 45.0, 30.0, 5.0}) {
    const double th = deg * std::numbers::pi / 180;
    const double vn = v * std::sin(th), vte = mu * v * std::sin(th) * std::cos(th);
    const double expected = std::sqrt(vn * vn + beta * beta * vte * vte);
    EXPECT_NEAR(equivalent_velocity(v, deg, psi), expected, 1e-12 * v) << deg;
    // Between the normal component and the impact velocity when ψ sinθ ≤ 1 (the paper's remark).
    EXPECT_GE(equivalent_velocity(v, deg, psi), vn * (1 - 1e-15)) << deg;
    EXPECT_LE(equivalent_velocity(v, deg, psi), v) << deg;
    EXPECT_NEAR(specific_energy(v, deg, psi), 0.5 * expected * expected, 1e-12 * v * v) << deg;
  }
  EXPECT_EQ(equivalent_velocity(40, 90, 0.27), 40.0);  // normal impact: v_eq = v exactly
  EXPECT_EQ(equivalent_velocity(40, 60, 0.27), equivalent_velocity(40, 60, -0.27));  // ψ enters squared
}

TEST(FitVogelPeukert, GradientMatchesCentralDifferences) {
  // Away from the kink the model is smooth: central differences with step h have error O(h²)
  // (≈ 1e-10 relative at these steps), far below the 1e-6 tolerance.
  for (double w : {150.0, 450.0, 1800.0}) {
    const auto g = breakage_probability_gradient(paper, w);
    const double hf = 1e-6 * paper.f_mat, hw = 1e-4;
    VogelPeukert up = paper, dn = paper;
    up.f_mat += hf, dn.f_mat -= hf;
    EXPECT_NEAR(g.d_f_mat, (breakage_probability(up, w) - breakage_probability(dn, w)) / (2 * hf), 1e-6 * std::abs(g.d_f_mat));
    up = dn = paper;
    up.w_min += hw, dn.w_min -= hw;
    EXPECT_NEAR(g.d_w_min, (breakage_probability(up, w) - breakage_probability(dn, w)) / (2 * hw), 1e-6 * std::abs(g.d_w_min));
    EXPECT_NEAR(g.d_energy, (breakage_probability(paper, w + hw) - breakage_probability(paper, w - hw)) / (2 * hw),
                1e-6 * g.d_energy);
  }
  for (double deg : {75.0, 45.0, 30.0}) {
    const double psi = 0.27, h = 1e-6;
    const double fd = (specific_energy(40, deg, psi + h) - specific_energy(40, deg, psi - h)) / (2 * h);
    EXPECT_NEAR(specific_energy_d_psi(40, deg, psi), fd, 1e-6 * fd) << deg;
  }
  // Below the threshold nothing depends on the parameters; at it, the branch above is used.
  const auto below = breakage_probability_gradient(paper, 50.0);
  EXPECT_EQ(below.d_f_mat, 0.0);
  EXPECT_EQ(below.d_w_min, 0.0);
  EXPECT_DOUBLE_EQ(breakage_probability_gradient(paper, paper.w_min).d_w_min, -paper.rate());
}
