// Energy bookkeeping and determinism of a small bonded cluster hitting the plate
// (docs/physics.md "Energy bookkeeping", "Neighbour search and determinism").
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/rng.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
Assembly cluster(int n, std::uint64_t seed) { return test::lattice_cluster(n, seed); }

ImpactSetup impact(double v, double angle, double end_time, int threads = 1) {
  ImpactSetup s;
  s.velocity = v;
  s.angle_deg = angle;
  s.end_time = end_time;
  s.threads = threads;
  s.parallel_min = 1;  // parallel loops even for this small cluster
  return s;
}

double drift(const Engine& e) {
  const auto& en = e.energy();
  double worst = 0;
  for (const auto& s : en) worst = std::max(worst, std::abs(s.total - en.front().total));
  return worst / en.front().kinetic;
}
}  // namespace

TEST(Energy, ElasticFrictionlessUnbreakableClusterConservesEnergy) {
  const Scene scene = test::paper_scene({"contact.particle_plate.restitution=1", "contact.particle_particle.restitution=1",
                                         "contact.particle_plate.static_friction=0", "contact.particle_particle.static_friction=0",
                                         "contact.particle_plate.rolling_friction=0", "contact.particle_particle.rolling_friction=0",
                                         "bond.tensile_strength=1e300", "bond.compressive_strength=1e300",
                                         "bond.shear_strength=1e300", "numerics.energy_interval=1e-7"});
  const Assembly a = cluster(4, 1);
  ASSERT_GT(a.bond_count(), 100u);
  Engine e = impact_engine(scene, a, impact(10, 60, 4e-5));
  e.run();
  EXPECT_EQ(e.broken(ebpm::FailureMode::tension) + e.broken(ebpm::FailureMode::compression) +
                e.broken(ebpm::FailureMode::shear), 0);
  std::cout << "energy drift (elastic cluster): " << drift(e) << "\n";
  EXPECT_LT(drift(e), 1e-3);
  // The cluster has bounced: kinetic energy went into the bonds and the plate and came back.
  double min_kinetic = 1e300;
  for (const auto& s : e.energy()) min_kinetic = std::min(min_kinetic, s.kinetic);
  EXPECT_LT(min_kinetic, 0.9 * e.energy().front().kinetic);
  EXPECT_GT(e.velocity()[0][2], 0.0);
}

TEST(Energy, DissipationAccountsForTheLossWithDampingFrictionAndBreakage) {
  const Scene scene = test::paper_scene({"numerics.energy_interval=1e-7"});
  const Assembly a = cluster(4, 2);
  Engine e = impact_engine(scene, a, impact(30, 45, 6e-5));
  e.run();
  const auto& last = e.energy().back();
  const std::int64_t broken = e.broken(ebpm::FailureMode::tension) + e.broken(ebpm::FailureMode::compression) +
                              e.broken(ebpm::FailureMode::shear);
  EXPECT_GT(broken, 0);
  EXPECT_GT(last.dissipated, 0.05 * e.energy().front().kinetic);
  std::cout << "energy drift (damped, breaking cluster): " << drift(e) << ", broken " << broken << "\n";
  EXPECT_LT(drift(e), 3e-3);  // measured 1.0e-3 at ξ = 0.05, 2.6e-4 at ξ = 0.0125 (second order)
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  const Scene scene = test::paper_scene({"numerics.energy_interval=1e-6"});
  const Assembly a = cluster(5, 3);
  Engine one = impact_engine(scene, a, impact(40, 60, 4e-5, 1));
  Engine two = impact_engine(scene, a, impact(40, 60, 4e-5, 2));
  one.run();
  two.run();
  ASSERT_EQ(one.steps(), two.steps());
  EXPECT_GT(one.broken(ebpm::FailureMode::tension) + one.broken(ebpm::FailureMode::shear), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(one.position()[i], two.position()[i]) << i;
    ASSERT_EQ(one.velocity()[i], two.velocity()[i]) << i;
    ASSERT_EQ(one.angular_velocity()[i], two.angular_velocity()[i]) << i;
  }
  EXPECT_EQ(one.intact(), two.intact());
  EXPECT_EQ(one.failure_mode(), two.failure_mode());
  ASSERT_EQ(one.energy().size(), two.energy().size());
  for (std::size_t k = 0; k < one.energy().size(); ++k) ASSERT_EQ(one.energy()[k].total, two.energy()[k].total) << k;
}
