// Paper-size packs (label "slow"; ctest -L slow): the figures docs/tools/pack.md promises on the shipped
// scenes `paper-80mm` (≈ 13,300 spheres) and `paper` (≈ 25,900), both at solid fraction 0.63.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bond/bond.hpp"
#include "core/scene.hpp"
#include "pack/pack.hpp"
#include "support/pack_checks.hpp"

using namespace dembreak;

namespace {
void check_scene(const std::string& name, double expected_count, double bonds_lo, double bonds_hi) {
  const Scene s = load_scene(std::string(DEMBREAK_SOURCE_DIR) + "/data/scenes/" + name + ".json");
  const auto start = std::chrono::steady_clock::now();
  const Packing p = pack_spheres(s.assembly, s.assembly.seed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& a = s.assembly;
  EXPECT_NEAR(static_cast<double>(p.stats.count), expected_count, 0.03 * expected_count);
  EXPECT_NEAR(p.stats.solid_fraction, 0.63, 0.01);
  EXPECT_LE(p.stats.max_overlap_ratio, 1e-4);  // the aim; the limit is 1e-2
  for (std::size_t i = 0; i < p.radius.size(); ++i) ASSERT_LE(p.position[i].norm() + p.radius[i], a.radius) << i;
  // KS at the 1 % level: D < 1.628 / √N.
  EXPECT_LT(test::ks_uniform(p.radius, a.particle_radius_min, a.particle_radius_max),
            1.628 / std::sqrt(static_cast<double>(p.radius.size())));
  const Bonds b = make_bonds(p.position, p.radius, s.bond.contact_radius_multiplier, s.bond.radius_multiplier);
  const BondStats st = bond_stats(b, p.radius.size());
  EXPECT_GE(st.per_particle, bonds_lo);
  EXPECT_LE(st.per_particle, bonds_hi);
  std::printf("%s: %lld spheres, solid fraction %.4f, max overlap %.2e r_min, %lld FIRE/MD steps, %d compression(s), "
              "%lld bonds (%.3f per particle, coordination %.2f, %lld isolated), %.1f s\n",
              name.c_str(), static_cast<long long>(p.stats.count), p.stats.solid_fraction, p.stats.max_overlap_ratio,
              static_cast<long long>(p.stats.iterations), p.stats.attempts, static_cast<long long>(st.bonds),
              st.per_particle, st.mean_coordination, static_cast<long long>(st.isolated), seconds);
}
}  // namespace

// Bonds per particle 3.9–4.6 at φ 0.63 (the paper's 3.50 is not reachable with η = 1.1).
TEST(SlowPack, Paper80mm) { check_scene("paper-80mm", 13300, 3.9, 4.6); }
TEST(SlowPack, Paper) { check_scene("paper", 25900, 3.9, 4.6); }
