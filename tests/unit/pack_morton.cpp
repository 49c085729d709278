#include <gtest/gtest.h>

#include "pack/pack.hpp"

using namespace dembreak;

TEST(PackMorton, OrdersTheOctantsOfACubeAsTheZCurve) {
  // The eight octant centres of [-1, 1]³ in Z order: x is the most significant bit, then y, z.
  Vec3Array x;
  for (int k = 7; k >= 0; --k) x.emplace_back(k & 4 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 1 ? 0.5 : -0.5);
  const auto order = morton_order(x, 1.0);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], 7 - i);
}

TEST(PackMorton, TiesKeepTheInputOrder) {
  const Vec3Array x(5, Vec3(0.1, 0.2, 0.3));
  const auto order = morton_order(x, 1.0);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
}
