// Size distribution and breakage ratio (paper §4.2.2, Fig. 17) on hand-built cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analysis/size_distribution.hpp"

using namespace dembreak;

TEST(AnalysisSizeDistribution, CumulativeUndersizeByHand) {
  // Fragments (size ratio, mass): (1.0, 6), (0.05, 1), (0.3, 2), (0.05, 1); initial mass 10.
  const std::vector<double> ratio{1.0, 0.05, 0.3, 0.05}, mass{6, 1, 2, 1};
  const auto d = cumulative_undersize(ratio, mass, 10.0);
  ASSERT_EQ(d.size(), 3u);  // the two 0.05 fragments make one step
  EXPECT_DOUBLE_EQ(d[0].size_ratio, 0.05);
  EXPECT_DOUBLE_EQ(d[0].cumulative_mass_fraction, 0.2);
  EXPECT_DOUBLE_EQ(d[1].size_ratio, 0.3);
  EXPECT_DOUBLE_EQ(d[1].cumulative_mass_fraction, 0.4);
  EXPECT_DOUBLE_EQ(d[2].size_ratio, 1.0);
  EXPECT_DOUBLE_EQ(d[2].cumulative_mass_fraction, 1.0);
  // Debris is strictly below the cut.
  EXPECT_DOUBLE_EQ(breakage_ratio(ratio, mass, 10.0, 0.05), 0.0);
  EXPECT_DOUBLE_EQ(breakage_ratio(ratio, mass, 10.0, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(breakage_ratio(ratio, mass, 10.0, 0.5), 0.4);
  EXPECT_DOUBLE_EQ(breakage_ratio(ratio, mass, 10.0, 1.5), 1.0);
}

TEST(AnalysisSizeDistribution, IntactBodyIsOneStepAtOne) {
  const std::vector<double> ratio{1.0}, mass{3.5};
  const auto d = cumulative_undersize(ratio, mass, 3.5);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_DOUBLE_EQ(d[0].cumulative_mass_fraction, 1.0);
  for (double cut : standard_debris_cuts) EXPECT_DOUBLE_EQ(breakage_ratio(ratio, mass, 3.5, cut), 0.0);
}

TEST(AnalysisSizeDistribution, FullyPulverisedIsAllDebris) {
  // N equal singletons of size ratio 0.02: everything is debris at every standard cut.
  const std::vector<double> ratio(50, 0.02), mass(50, 0.1);
  for (double cut : standard_debris_cuts) EXPECT_NEAR(breakage_ratio(ratio, mass, 5.0, cut), 1.0, 1e-12);
  const auto d = cumulative_undersize(ratio, mass, 5.0);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].cumulative_mass_fraction, 1.0, 1e-12);
}

TEST(AnalysisSizeDistribution, AllDebrisIsExactlyOneWhateverTheSummationOrder) {
  // The initial mass is summed in particle order, the fragments' masses in fragment order: with
  // all of them debris the ratio must be exactly 1 (the fit refuses a breakage ratio above 1),
  // although the two sums can differ by a few ulp. Masses of a paper-like body (radii 1.15–1.71 mm).
  std::vector<double> mass;
  for (int k = 0; k < 2000; ++k) {
    const double r = 1.15e-3 + 0.56e-3 * std::fmod(0.618033988749895 * k, 1.0);
    mass.push_back(4.0 / 3.0 * 3.141592653589793 * r * r * r * 2650);
  }
  const std::vector<double> ratio(mass.size(), 0.01);
  int above_one = 0;
  for (std::size_t shift = 1; shift < 200; shift += 7) {
    std::vector<double> in_particle_order(mass);
    std::rotate(in_particle_order.begin(), in_particle_order.begin() + static_cast<std::ptrdiff_t>(shift),
                in_particle_order.end());
    double m0 = 0;
    for (double m : in_particle_order) m0 += m;
    double raw = 0;
    for (double m : mass) raw += m;
    above_one += raw / m0 > 1;  // the case the rounding guard is for
    EXPECT_EQ(breakage_ratio(ratio, mass, m0, 0.1), 1.0) << shift;
    EXPECT_EQ(cumulative_undersize(ratio, mass, m0).back().cumulative_mass_fraction, 1.0) << shift;
  }
  EXPECT_GT(above_one, 0);  // the orders above do produce a sum above m0
  // More than rounding is not hidden: a debris mass 10 % above the initial mass stays 1.1.
  EXPECT_NEAR(breakage_ratio(std::vector<double>{0.01}, std::vector<double>{1.1}, 1.0, 0.1), 1.1, 1e-15);
}
