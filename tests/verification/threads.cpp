// Bitwise identity across thread counts (docs/architecture.md "Conventions"): a breaking cluster
// hitting the plate at 40 m/s and 60°, with every fifth sphere spinning fast enough that its bonds
// leave the SIMD lanes for the scalar path, run with 1, 2 and 3 threads (the bonds split into that
// many ranges, each adding its end loads and deferring the ends of spheres an earlier range owns)
// ends in the same bits: positions, velocities, spins, forces, bond state, energy series. So does
// the same run with the broken bonds never moved out of the kernel's range (compact_bonds off).
#include <gtest/gtest.h>

#include <string>

#include "sim/impact.hpp"
#include "support/engine_compare.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
Engine spinning_impact(int threads, bool compact_bonds = true) {
  const Scene scene = test::paper_scene();
  const Assembly a = test::lattice_cluster(6, 9);
  ImpactSetup s;
  s.velocity = 40;
  s.angle_deg = 60;
  s.end_time = 4e-5;
  s.threads = threads;
  s.parallel_min = 1;  // every loop parallel, however short
  s.compact_bonds = compact_bonds;
  ImpactModel model = make_impact(scene, a, s);
  // ~0.1 rad per step about any axis (Δt ≈ 3e-8 s): beyond the lanes' series (kLaneSpinLimit).
  for (std::size_t i = 0; i < model.particles.size(); i += 5) model.particles.angular_velocity[i] = Vec3(3e6, -3e6, 3e6);
  return Engine(engine_config(scene, s), model.bounds, std::move(model.particles), std::move(model.bonds),
                std::move(model.walls));
}
}  // namespace

TEST(Threads, OneTwoAndThreeThreadsGiveTheSameBits) {
  Engine one = spinning_impact(1);
  one.run();
  const std::int64_t broken =
      one.broken(FailureMode::tension) + one.broken(FailureMode::compression) + one.broken(FailureMode::shear);
  ASSERT_GT(broken, 0);                  // breaks and new contacts are exercised,
  ASSERT_GT(one.scalar_bond_steps(), 0);  // and the scalar path
  for (int threads : {2, 3}) {
    Engine e = spinning_impact(threads);
    e.run();
    SCOPED_TRACE(std::to_string(threads) + " threads");
    test::expect_identical(e, one);
  }
}

TEST(Threads, MovingBrokenBondsOutOfTheKernelChangesNoBit) {
  // The layout of the kernel's slots is not physics: with and without compaction, on 1 and 3
  // threads, the same bits. After every step of the compacted run the broken bonds left in the
  // kernel's range are fewer than 1/16 of it (or none), and compaction has run while bonds were
  // still live.
  for (int threads : {1, 3}) {
    Engine plain = spinning_impact(threads, false);
    plain.run();
    Engine compacted = spinning_impact(threads, true);
    const std::size_t bonds = compacted.bond_pairs().size() / 2;
    bool compacted_with_live_bonds = false;
    while (compacted.steps() < compacted.steps_planned()) {
      compacted.step();
      const auto broken = static_cast<std::size_t>(compacted.broken(FailureMode::tension) +
                                                   compacted.broken(FailureMode::compression) +
                                                   compacted.broken(FailureMode::shear));
      const std::size_t live = compacted.kernel_bonds(), broken_in_kernel = broken - (bonds - live);
      ASSERT_TRUE(broken_in_kernel == 0 || 16 * broken_in_kernel < live) << broken_in_kernel << " of " << live;
      compacted_with_live_bonds = compacted_with_live_bonds || (live < bonds && live > 0);
    }
    EXPECT_TRUE(compacted_with_live_bonds);
    EXPECT_EQ(plain.kernel_bonds(), bonds);  // off: the kernel ran over every bond
    SCOPED_TRACE(std::to_string(threads) + " threads");
    test::expect_identical(compacted, plain);
  }
}
