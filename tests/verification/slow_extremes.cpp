// The long-run extreme (docs/speed-accuracy.md): energy drift over 10⁶ steps, measured and bounded. Label "slow"
// (ctest -L slow), left out of the default suite.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/rng.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
/// A jittered 3×3×3 cubic lattice (radii in [0.9, 1] r̄), bonded by |xA − xB| ≤ 1.1 (rA + rB),
/// every sphere given a random velocity of ~0.05 m/s and spin of ~50 rad/s: a free body
/// vibrating in all its bond modes (no plate, no damping path: e = 1, unbreakable bonds).
Assembly vibrating_cluster() {
  Rng rng(6);  // the velocities; the lattice draws from its own Rng(5)
  Assembly a = test::lattice_cluster(3, 5);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a.velocity[i] = 0.05 * Vec3(rng.normal(), rng.normal(), rng.normal());
    a.angular_velocity[i] = 50 * Vec3(rng.normal(), rng.normal(), rng.normal());
  }
  a.has_velocities = true;
  return a;
}
}  // namespace

TEST(SlowExtremes, EnergyDriftPerMillionSteps) {
  const Scene scene = test::paper_scene({"plate=null", "contact.particle_particle.restitution=1",
                                         "contact.particle_particle.static_friction=0",
                                         "contact.particle_particle.rolling_friction=0", "bond.tensile_strength=1e300",
                                         "bond.compressive_strength=1e300", "bond.shear_strength=1e300",
                                         "numerics.energy_interval=1e-5", "numerics.energy_tolerance=1"});
  const Assembly a = vibrating_cluster();
  ImpactSetup setup;
  setup.velocity = 0;
  setup.end_time = 1;
  Engine e = impact_engine(scene, a, setup);
  const std::int64_t steps = 1000000;
  const double e0 = e.energy().front().total;
  for (std::int64_t s = 0; s < steps; ++s) e.step();
  ASSERT_EQ(e.steps(), steps);
  // Secular drift: a least-squares slope of E_total(t) over the samples, per 10⁶ steps, relative
  // to the initial energy; the worst excursion too. Velocity Verlet is symplectic for the linear
  // bonds (constant K): the error oscillates at O(Δt²) and does not grow. The small rotation of
  // the bond frames (not symplectic) may add a slow drift: bounded here at 1e-5 per 10⁶ steps.
  double st = 0, se = 0, stt = 0, ste = 0;
  const auto& en = e.energy();
  for (const auto& s : en) {
    st += s.time;
    se += s.total;
    stt += s.time * s.time;
    ste += s.time * s.total;
  }
  const double n = static_cast<double>(en.size());
  const double slope = (n * ste - st * se) / (n * stt - st * st);  // J/s
  const double drift = slope * e.time_step() * 1e6 / e0;
  std::cout << "long run: " << steps << " steps of " << e.time_step() << " s, " << a.bond_count()
            << " bonds, drift per 1e6 steps " << drift << " of E_total(0) = " << e0
            << " J, max excursion " << e.max_energy_error() << "\n";
  EXPECT_LT(std::abs(drift), 1e-5);  // measured 5.8e-7 (max excursion 4.8e-4)
  EXPECT_LT(e.max_energy_error(), 1e-2);
  EXPECT_EQ(e.broken(ebpm::FailureMode::tension) + e.broken(ebpm::FailureMode::compression) +
                e.broken(ebpm::FailureMode::shear), 0);
}
