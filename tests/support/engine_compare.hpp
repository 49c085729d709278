#pragma once
// Bit-for-bit comparison of two engines' states (restart and thread-count identity tests).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "sim/engine.hpp"

namespace dembreak::test {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Every result an impact writes, the forces of the last step and the energy and history series.
inline void expect_identical(const Engine& a, const Engine& b) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_TRUE(same_bits(a.position(), b.position()));
  EXPECT_TRUE(same_bits(a.velocity(), b.velocity()));
  EXPECT_TRUE(same_bits(a.angular_velocity(), b.angular_velocity()));
  EXPECT_TRUE(same_bits(a.force(), b.force()));
  EXPECT_TRUE(same_bits(a.torque(), b.torque()));
  EXPECT_TRUE(same_bits(a.intact(), b.intact()));
  EXPECT_TRUE(same_bits(a.failure_mode(), b.failure_mode()));
  EXPECT_TRUE(same_bits(a.break_time(), b.break_time()));
  EXPECT_TRUE(same_bits(a.stress_ratio(), b.stress_ratio()));
  ASSERT_EQ(a.energy().size(), b.energy().size());
  for (std::size_t k = 0; k < a.energy().size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.energy()[k], &b.energy()[k], sizeof(EnergySample)), 0) << "energy sample " << k;
    EXPECT_EQ(a.history()[k].plate_force, b.history()[k].plate_force);
    EXPECT_EQ(a.history()[k].contacts, b.history()[k].contacts);
  }
  EXPECT_EQ(a.max_energy_error(), b.max_energy_error());
  EXPECT_EQ(a.neighbor_rebuilds(), b.neighbor_rebuilds());
}

}  // namespace dembreak::test
