// pack: what docs/tools/pack.md promises, on small assemblies (the paper-size packs are in
// slow_pack_paper.cpp). Every check is against an independent computation: the formula for N,
// a brute-force O(N²) overlap scan, a hand-rolled Kolmogorov–Smirnov test, a bit-by-bit Morton code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/errors.hpp"
#include "pack/pack.hpp"
#include "support/pack_checks.hpp"

using namespace dembreak;
using test::brute_max_overlap;
using test::ks_critical;
using test::ks_uniform;

namespace {

/// A sphere of radius R.
AssemblyParams assembly(double R, double phi, double r_min = 1.15e-3, double r_max = 1.71e-3) {
  AssemblyParams a = test::uniform_assembly("sphere", phi, r_min, r_max);
  a.radius = R;
  return a;
}

/// Morton code by interleaving bit by bit (independent of the library's magic-number spread).
std::uint64_t morton_bitwise(const Vec3& x, double half) {
  std::uint64_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double c = std::clamp((x[k] + half) * static_cast<double>((1 << 21) - 1) / (2 * half), 0.0,
                                static_cast<double>((1 << 21) - 1));
    q[k] = static_cast<std::uint64_t>(c);
  }
  std::uint64_t code = 0;
  for (int bit = 20; bit >= 0; --bit)
    for (int k = 0; k < 3; ++k) code = code << 1 | ((q[k] >> bit) & 1);
  return code;
}

// A 24 mm sphere at 0.585 (about 330 spheres; goes through the thermostatted compression) and a
// 10 mm one at 0.55 (FIRE growth only). Packed once for all tests.
const Packing& dense() {
  static const Packing p = pack_spheres(assembly(0.012, 0.585), 1);
  return p;
}
const Packing& loose() {
  static const Packing p = pack_spheres(assembly(0.010, 0.55), 1);
  return p;
}

}  // namespace

TEST(PackCount, FromTargetSolidFraction) {
  // N E[r³] = φ R³ with E[r³] by a 10⁵-point midpoint rule (error ~1e-10 relative).
  const auto a = assembly(0.05, 0.63);
  double m3 = 0;
  const int k = 100000;
  for (int i = 0; i < k; ++i) {
    const double r = a.particle_radius_min + (i + 0.5) / k * (a.particle_radius_max - a.particle_radius_min);
    m3 += r * r * r / k;
  }
  EXPECT_EQ(particle_count(a), std::llround(0.63 * std::pow(0.05, 3) / m3));
  EXPECT_NEAR(static_cast<double>(particle_count(a)), 25900, 0.03 * 25900);  // README: ≈ 25,900
  EXPECT_NEAR(static_cast<double>(particle_count(assembly(0.04, 0.63))), 13300, 0.03 * 13300);  // ≈ 13,300
  EXPECT_EQ(particle_count(assembly(0.002, 1e-6)), 1);  // never zero
}

TEST(PackRadii, PassKolmogorovSmirnovAgainstUniform) {
  const auto& p = dense();
  const double crit = ks_critical(p.radius.size(), 0.01);
  EXPECT_LT(ks_uniform(p.radius, 1.15e-3, 1.71e-3), crit);
  EXPECT_GE(*std::min_element(p.radius.begin(), p.radius.end()), 1.15e-3);
  EXPECT_LE(*std::max_element(p.radius.begin(), p.radius.end()), 1.71e-3);
  // The test has power: the same radii read against a shifted range, or a sample with density
  // ∝ r (r = lo + (hi − lo)√u), are rejected.
  EXPECT_GT(ks_uniform(p.radius, 1.25e-3, 1.81e-3), crit);
  Rng rng(3);
  std::vector<double> skewed(p.radius.size());
  for (auto& r : skewed) r = 1.15e-3 + 0.56e-3 * std::sqrt(rng.uniform());
  EXPECT_GT(ks_uniform(skewed, 1.15e-3, 1.71e-3), crit);
}

TEST(PackGeometry, EverySphereInsideTheAssembly) {
  for (const Packing* p : {&dense(), &loose()}) {
    const double R = p == &dense() ? 0.012 : 0.010;
    for (std::size_t i = 0; i < p->radius.size(); ++i) ASSERT_LE(p->position[i].norm() + p->radius[i], R) << i;
  }
}

TEST(PackGeometry, OverlapBelowAimAndReportedExactly) {
  for (const Packing* p : {&dense(), &loose()}) {
    const double brute = brute_max_overlap(*p);
    EXPECT_LE(brute, 1e-4 * 1.15e-3);  // the aim of docs/tools/pack.md (the limit is 1e-2 r_min)
    EXPECT_DOUBLE_EQ(p->stats.max_overlap, std::max(0.0, brute));
    EXPECT_DOUBLE_EQ(p->stats.max_overlap_ratio, p->stats.max_overlap / 1.15e-3);
  }
}

TEST(PackGeometry, SolidFractionIsTheVolumeOfTheDrawnSpheres) {
  const auto& p = dense();
  double v = 0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double phi = v / (4.0 / 3.0 * std::numbers::pi * std::pow(0.012, 3));
  EXPECT_NEAR(p.stats.solid_fraction, phi, 1e-12);
  // N is set from the mean volume, so φ scatters about the target with σ = φ CV(r³)/√N;
  // CV(r³) = 0.33 for this range. 4σ bound.
  EXPECT_NEAR(phi, 0.585, 4 * 0.585 * 0.33 / std::sqrt(static_cast<double>(p.radius.size())));
  EXPECT_EQ(p.stats.count, static_cast<std::int64_t>(p.radius.size()));
}

TEST(PackOrder, SortedAlongTheMortonCurve) {
  const auto& p = dense();
  for (std::size_t i = 1; i < p.position.size(); ++i)
    ASSERT_LE(morton_bitwise(p.position[i - 1], 0.012), morton_bitwise(p.position[i], 0.012)) << i;
}

TEST(PackDeterminism, SameSeedBitwiseIdenticalOtherSeedDifferent) {
  const Packing again = pack_spheres(assembly(0.012, 0.585), 1);
  const auto& p = dense();
  ASSERT_EQ(again.position.size(), p.position.size());
  EXPECT_EQ(std::memcmp(again.position.data(), p.position.data(), p.position.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(again.radius.data(), p.radius.data(), p.radius.size() * sizeof(double)), 0);

  const Packing other = pack_spheres(assembly(0.012, 0.585), 2);
  // Another seed draws other radii and places them elsewhere: no sphere keeps its place.
  std::size_t same = 0;
  const std::size_t n = std::min(other.position.size(), p.position.size());
  for (std::size_t i = 0; i < n; ++i) same += (other.position[i] - p.position[i]).norm() < 1e-9;
  EXPECT_EQ(same, 0u);
}

TEST(PackErrors, UnpackableAssembliesNameKeyAndValue) {
  auto expect_message = [](const AssemblyParams& a, const std::string& part) {
    try {
      pack_spheres(a, 1, {}, "scene.json");
      ADD_FAILURE() << "no error for " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("scene.json: ", 0), 0u) << e.what();
    }
  };
  expect_message(assembly(0.05, 0.9), "assembly.solid_fraction: above what a random packing");
  expect_message(assembly(0.05, 0.9), "got 0.9");
  expect_message(assembly(0.05, 0.6, 2e-3, 1e-3), "assembly.particle_radius_max: must be >= particle_radius_min");
  expect_message(assembly(1e-3, 0.6), "assembly.radius: the assembly must hold at least one particle");
  EXPECT_NO_THROW(check_packable(assembly(0.05, max_random_solid_fraction), "x"));
}

TEST(PackErrors, JammedPackingIsARunError) {
  // 0.66 in a sphere only ~5 diameters across is far above what the wall allows: the packer
  // tries, jams, and reports the overlap instead of returning it.
  PackOptions fast;
  fast.anneal_steps = 200;
  fast.max_attempts = 1;
  fast.final_iterations = 2000;
  try {
    pack_spheres(assembly(0.008, 0.66), 1, {}, "scene.json", fast);
    ADD_FAILURE() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("jammed"), std::string::npos) << e.what();
  }
}
