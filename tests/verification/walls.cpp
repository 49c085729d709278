// Planar walls (sim/wall.hpp, docs/physics.md "Walls") against closed forms: a sphere squeezed
// between two platens driven towards each other is a Hertz contact on each side with δ = the
// platen's travel, and the platens' work is the elastic energy they store; a frictionless elastic
// sphere reflects off a tilted wall, v' = v − 2 (v·n̂) n̂.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/engine.hpp"
#include "sim/model.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
const std::vector<std::string> elastic_frictionless = {
    "contact.particle_plate.restitution=1", "contact.particle_plate.static_friction=0",
    "contact.particle_plate.rolling_friction=0", "impact.gravity=[0,0,0]"};

Engine make_engine(const Scene& scene, const Assembly& a, std::vector<PlanarWall> walls, double end_time) {
  RunOptions run;
  run.end_time = end_time;
  Particles p = make_particles(a, scene.particle.density);
  BondSet b = make_bonds(a, scene.bond, 1, p.position);
  const TimeStepBounds bounds = time_step_bounds(p, b, scene.particle, scene.bond);
  return Engine(engine_config(scene, run), bounds, std::move(p), std::move(b), std::move(walls));
}
}  // namespace

TEST(Walls, SqueezedSphereIsHertzOnBothPlatensAndTheirWorkIsStored) {
  const Scene scene = test::paper_scene(elastic_frictionless);
  const double r = 1.43e-3, speed = 0.01, ramp = 2e-5;
  Assembly a = test::make_assembly({Vec3(0, 0, r)}, {r});
  PlanarWall bottom, top;
  bottom.name = "bottom";
  bottom.speed = speed;
  bottom.ramp_time = ramp;
  top.name = "top";
  top.point = Vec3(0, 0, 2 * r);
  top.normal = Vec3(0, 0, -1);
  top.speed = speed;
  top.ramp_time = ramp;
  Engine e = make_engine(scene, a, {bottom, top}, 2e-4);
  const double E_star = 1 / ((1 - std::pow(scene.particle.poisson_ratio, 2)) / scene.particle.youngs_modulus +
                             (1 - std::pow(scene.plate->poisson_ratio, 2)) / scene.plate->youngs_modulus);
  int checked = 0;
  while (e.steps() < e.steps_planned()) {
    e.step();
    if (e.steps() % 200 != 0) continue;
    const double delta = bottom.travel(e.time());  // the sphere stays centred: δ = travel on each side
    const double hertz = 4.0 / 3.0 * E_star * std::sqrt(r) * std::pow(delta, 1.5);
    EXPECT_NEAR(e.wall_force(0), hertz, 1e-9 * hertz) << "t = " << e.time();
    EXPECT_EQ(e.wall_force(0), e.wall_force(1));
    EXPECT_EQ(e.wall_travel(1), delta);
    ++checked;
  }
  EXPECT_GT(checked, 5);
  EXPECT_EQ(e.position()[0][2], r);  // symmetric to the last bit
  // The platens' work (booked trapezoidally) is the elastic energy of the two contacts: the
  // balance closes to the rule's O(Δt²) error.
  const auto& s = e.energy().back();
  const double delta = bottom.travel(e.time());
  const double stored = 2 * 8.0 / 15.0 * E_star * std::sqrt(r) * std::pow(delta, 2.5);
  EXPECT_NEAR(s.contact, stored, 1e-9 * stored);
  EXPECT_NEAR(s.work, stored, 1e-4 * stored);
  EXPECT_LT(e.max_energy_error(), 1e-4);
}

TEST(Walls, FrictionlessElasticSphereReflectsOffATiltedWall) {
  const Scene scene = test::paper_scene(elastic_frictionless);
  const double r = 1.43e-3, a_deg = 30, rad = a_deg * std::numbers::pi / 180;
  PlanarWall wall;
  wall.normal = Vec3(std::sin(rad), 0, std::cos(rad));
  const Vec3 v0(0.3, 0.2, -1.0);
  Assembly a = test::make_assembly({wall.normal * (r * 1.0001)}, {r});
  a.velocity = {v0};
  a.has_velocities = true;
  Engine e = make_engine(scene, a, {wall}, 4e-5);
  e.run();
  const Vec3 expected = v0 - 2 * v0.dot(wall.normal) * wall.normal;
  // Velocity Verlet on the Hertz contact: the rebound speed is exact to O(Δt²), measured ~1e-7.
  EXPECT_NEAR((e.velocity()[0] - expected).norm(), 0, 1e-5 * v0.norm());
  EXPECT_NEAR(e.angular_velocity()[0].norm(), 0, 1e-12);
  EXPECT_EQ(e.wall_force(0), 0);  // apart again
}
