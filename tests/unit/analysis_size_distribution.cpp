// Size distribution and breakage ratio (paper §4.2.2, Fig. 17) on hand-built cases.
#include <gtest/gtest.h>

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
