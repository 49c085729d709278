// measure-strength on synthetic force series: the UCS and BTS formulas, the peak of the mean platen
// force, the strain at the peak and the secant modulus at half the peak, each against the value
// worked out by hand from the series (exact for a piecewise-linear record up to rounding: 1e-12).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/strength.hpp"
#include "core/errors.hpp"

using namespace dembreak;

namespace {

/// A record sampled every `dd` of approach: slope k1 up to force f1, slope k2 up to the peak fp,
/// then a linear drop to 0.3 fp over `drop`. Top and bottom differ by ±`skew` × F.
ForceSeries piecewise(double k1, double f1, double k2, double fp, double drop, double skew = 0, double dd = 1e-7) {
  ForceSeries s;
  const double d1 = f1 / k1, dp = d1 + (fp - f1) / k2;
  for (int i = 0;; ++i) {
    const double d = i * dd;
    double f;
    if (d <= d1)
      f = k1 * d;
    else if (d <= dp)
      f = f1 + k2 * (d - d1);
    else
      f = fp - 0.7 * fp * (d - dp) / drop;
    if (d > dp + drop) break;
    s.time.push_back(d / 0.1);  // approach at 0.1 m/s
    s.displacement.push_back(d);
    s.force_top.push_back(f * (1 + skew));
    s.force_bottom.push_back(f * (1 - skew));
  }
  return s;
}

}  // namespace

TEST(Strength, UniaxialPeakStrainAndSecantModulusExact) {
  // Slopes 2e8 N/m up to 400 N, then 1e8 N/m up to the peak of 1000 N (at δ 2e-6 + 6e-6 = 8e-6 m,
  // a sample: dd 1e-7). Half the peak (500 N) lies on the second segment: δ_50 = 2e-6 + 100/1e8
  // = 3e-6 m.
  const ForceSeries s = piecewise(2e8, 400, 1e8, 1000, 4e-6);
  const Specimen g{"uniaxial", 0.025, 0.05, 0.049};
  const StrengthResult r = measure_strength(s, g);
  const double area = std::numbers::pi * 0.025 * 0.025 / 4;
  EXPECT_NEAR(r.peak_force, 1000, 1e-9);
  EXPECT_NEAR(r.peak_displacement, 8e-6, 1e-18);
  EXPECT_NEAR(r.strength, 1000 / area, 1e-12 * 1000 / area);
  EXPECT_NEAR(r.strain_at_peak, 8e-6 / 0.049, 1e-15);
  EXPECT_NEAR(r.displacement_at_half_peak, 3e-6, 1e-17);
  EXPECT_NEAR(r.secant_stiffness, 500 / 3e-6, 1e-9 * 500 / 3e-6);
  ASSERT_TRUE(r.secant_modulus.has_value());
  const double e50 = (500 / area) / (3e-6 / 0.049);
  EXPECT_NEAR(*r.secant_modulus, e50, 1e-9 * e50);
  EXPECT_NEAR(r.force_imbalance_at_peak, 0, 1e-15);
  EXPECT_NEAR(r.final_force_fraction, 0.3, 1e-9);
}

TEST(Strength, BrazilianFormulaAndNoModulus) {
  // BTS = 2 F / (π D t): F 1000 N, D 0.1 m, t 0.2 m → 2000 / (0.02 π) = 31,830.99 Pa.
  const ForceSeries s = piecewise(1e8, 1000, 1e8, 1000, 1e-6);
  const StrengthResult r = measure_strength(s, {"brazilian", 0.1, 0.2, 0.1});
  EXPECT_NEAR(r.strength, 2000 / (0.02 * std::numbers::pi), 1e-8);
  EXPECT_NEAR(r.strength, 31830.988618, 1e-6);
  EXPECT_FALSE(r.secant_modulus.has_value());
}

TEST(Strength, PeakOfTheMeanForceAndImbalance) {
  // Top 5 % above the mean and bottom 5 % below: the mean is the series, the imbalance 0.1.
  const ForceSeries s = piecewise(1e8, 500, 5e7, 800, 2e-6, 0.05);
  const StrengthResult r = measure_strength(s, {"uniaxial", 0.02, 0.04, 0.04});
  EXPECT_NEAR(r.peak_force, 800, 1e-9);
  EXPECT_NEAR(r.force_top_at_peak, 840, 1e-9);
  EXPECT_NEAR(r.force_bottom_at_peak, 760, 1e-9);
  EXPECT_NEAR(r.force_imbalance_at_peak, 0.1, 1e-12);
}

TEST(Strength, BadSeriesNameTheDataset) {
  auto message = [](const ForceSeries& s, const Specimen& g) {
    try {
      measure_strength(s, g, "t.h5");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const Specimen g{"uniaxial", 0.02, 0.04, 0.04};
  ForceSeries s = piecewise(1e8, 500, 5e7, 800, 2e-6);
  ForceSeries short_top = s;
  short_top.force_top.pop_back();
  EXPECT_NE(message(short_top, g).find("t.h5: /loading/force_top: must have"), std::string::npos) << message(short_top, g);
  ForceSeries nan = s;
  nan.force_bottom[3] = std::nan("");
  EXPECT_NE(message(nan, g).find("t.h5: /loading/force_bottom: must be finite, got nan at index 3"), std::string::npos)
      << message(nan, g);
  ForceSeries zero = s;
  for (auto& f : zero.force_top) f = 0;
  for (auto& f : zero.force_bottom) f = 0;
  EXPECT_NE(message(zero, g).find("never carried a force"), std::string::npos) << message(zero, g);
  EXPECT_NE(message(ForceSeries{}, g).find("/loading/time: needs at least 2 samples, has 0"), std::string::npos);
  EXPECT_NE(message(s, {"triaxial", 0.02, 0.04, 0.04}).find("attribute loading_type: must be"), std::string::npos);
  EXPECT_NE(message(s, {"uniaxial", 0.02, 0.04, -1}).find("attribute platen_gap: must be finite and > 0, got -1"),
            std::string::npos);
}
