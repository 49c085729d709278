// Bitwise identity across thread counts (docs/architecture.md "Conventions"): a breaking cluster
// hitting the plate at 40 m/s and 60°, with every fifth sphere spinning fast enough that its bonds
// leave the SIMD lanes for the scalar path, run with 1, 2 and 3 threads (the bonds split into that
// many ranges, each adding its end loads and deferring the ends of spheres an earlier range owns)
// ends in the same bits: positions, velocities, spins, forces, bond state, energy series.
#include <gtest/gtest.h>

#include <string>

#include "sim/impact.hpp"
#include "support/engine_compare.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
Engine spinning_impact(int threads) {
  const Scene scene = test::paper_scene();
  const Assembly a = test::lattice_cluster(6, 9);
  ImpactSetup s;
  s.velocity = 40;
  s.angle_deg = 60;
  s.end_time = 4e-5;
  s.threads = threads;
  s.parallel_min = 1;  // every loop parallel, however short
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
