// What each physics switch saves (docs/physics.md "Model only what the scene requires"): Engine::step() on
// a bonded sphere of ~1,500 particles (the demo's size) built in code (a jittered FCC lattice cut to a sphere, bonded
// by the paper's rule |xA − xB| ≤ 1.1 (rA + rB)), in a 20 m/s normal impact with the paper's
// materials (data/scenes/paper.json). Every variant runs the same fixed number of steps from the
// same start, so the work compared is the same trajectory length; the counters are
// bond-steps/s and particle-steps/s. bench/README.md lists the figures and the commands.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "core/scene.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"

using namespace dembreak;

namespace {
// 1500 steps (90 µs at the paper's Δt: the first contact and its wave) unless
// DEMBREAK_BENCH_STEPS says otherwise (e.g. fewer under callgrind).
int steps_per_run() {
  const char* env = std::getenv("DEMBREAK_BENCH_STEPS");
  return env ? std::max(1, std::atoi(env)) : 1500;
}

/// FCC lattice cut to a sphere. bonded: nearest distance 2.04 r̄, radii in [0.9, 1] r̄, jitter
/// 0.02 r̄, bonded by the paper's rule. Otherwise a compressed granular ball: equal radii r̄ at
/// nearest distance 1.995 r̄ (every neighbour pair overlaps by 0.005 r̄), no bonds, so every step
/// evaluates ~6 Hertz–Mindlin contacts per sphere (the contact kernels' cost).
Assembly lattice_sphere(double radius, double rbar, std::uint64_t seed, bool bonded = true) {
  const double d = (bonded ? 2.04 : 1.995) * rbar, a = d * std::sqrt(2.0);  // FCC nearest distance d, cube edge a
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  const int n = static_cast<int>(radius / a) + 1;
  Rng rng(seed);
  Assembly as;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k)
        for (const Vec3& b : basis) {
          const Vec3 p = a * (Vec3(i, j, k) + b);
          if (p.norm() > radius - rbar) continue;
          if (!bonded) {
            as.position.push_back(p);
            as.radius.push_back(rbar);
            continue;
          }
          as.position.push_back(p + 0.02 * rbar * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
          as.radius.push_back(rbar * rng.uniform(0.9, 1.0));
        }
  const std::size_t count = as.radius.size();
  as.velocity.assign(count, Vec3::Zero());
  as.angular_velocity.assign(count, Vec3::Zero());
  if (!bonded) return as;
  for (std::size_t p = 0; p < count; ++p)  // brute force O(N²): fine for a benchmark's setup
    for (std::size_t q = p + 1; q < count; ++q) {
      const double dist = (as.position[q] - as.position[p]).norm();
      if (dist > 1.1 * (as.radius[p] + as.radius[q])) continue;
      as.bond_pairs.push_back(static_cast<std::int64_t>(p));
      as.bond_pairs.push_back(static_cast<std::int64_t>(q));
      as.bond_radius.push_back(0.5 * std::min(as.radius[p], as.radius[q]));
      as.bond_length.push_back(dist);
    }
  return as;
}

/// The source tree, from this file's path (the bench targets get no source-dir macro).
std::string source_dir() {
  const std::string file = __FILE__, tail = "bench/sim/engine_step_bench.cpp";
  return file.size() >= tail.size() ? file.substr(0, file.size() - tail.size()) : std::string("./");
}

const Assembly& bonded_assembly() {
  static const Assembly a = lattice_sphere(0.02, 1.43e-3, 1);
  return a;
}
const Assembly& granular_assembly() {
  static const Assembly a = lattice_sphere(0.02, 1.43e-3, 1, false);
  return a;
}

void run_steps(benchmark::State& state, const std::vector<std::string>& set, bool bonded = true, double angle = 90) {
  const Scene scene = load_scene(source_dir() + "data/scenes/paper.json", set);
  ImpactSetup setup;
  setup.velocity = 20;
  setup.angle_deg = angle;
  setup.end_time = 1;
  setup.threads = static_cast<int>(state.range(0));
  const Assembly& a = bonded ? bonded_assembly() : granular_assembly();
  if (!bonded) setup.velocity = 0;  // the compressed ball at rest, no plate (set by the caller)
  const int kSteps = steps_per_run();
  double contacts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Engine engine = impact_engine(scene, a, setup);
    state.ResumeTiming();
    for (int s = 0; s < kSteps; ++s) engine.step();
    benchmark::DoNotOptimize(engine.position().data());
    contacts = static_cast<double>(engine.history().back().contacts);
  }
  state.counters["contacts_at_end"] = contacts;
  const double steps = static_cast<double>(state.iterations()) * kSteps;
  state.counters["bond_steps_per_s"] = benchmark::Counter(steps * static_cast<double>(a.bond_count()),
                                                          benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] = benchmark::Counter(steps * static_cast<double>(a.size()),
                                                              benchmark::Counter::kIsRate);
  state.counters["particles"] = static_cast<double>(a.size());
  state.counters["bonds"] = static_cast<double>(a.bond_count());
}

const std::vector<std::string> no_rolling = {"contact.particle_particle.rolling_friction=0",
                                             "contact.particle_plate.rolling_friction=0"};
const std::vector<std::string> no_friction = {"contact.particle_particle.rolling_friction=0",
                                              "contact.particle_plate.rolling_friction=0",
                                              "contact.particle_particle.static_friction=0",
                                              "contact.particle_plate.static_friction=0"};
}  // namespace

// The paper's scene as it is: bonds, plate, friction and rolling friction on, no gravity.
void BM_Paper(benchmark::State& s) { run_steps(s, {}); }
// Rolling friction off (μ_r = 0): the template without the rolling torque.
void BM_NoRolling(benchmark::State& s) { run_steps(s, no_rolling); }
// Friction off (μ_s = μ_r = 0): no tangential history at all.
void BM_NoFriction(benchmark::State& s) { run_steps(s, no_friction); }
// Gravity on: one multiply-add per particle and the work integral at samples.
void BM_Gravity(benchmark::State& s) { run_steps(s, {"impact.gravity=[0,0,-9.81]"}); }
// No plate (a free body: nothing is translated, no plate list).
void BM_NoPlate(benchmark::State& s) { run_steps(s, {"plate=null"}); }
// Energy sampled every step instead of every 1e-5 s (≈ 165 steps): the cost the interval saves.
void BM_EnergyEveryStep(benchmark::State& s) { run_steps(s, {"numerics.energy_interval=1e-12"}); }
// All bonds broken at first load (strengths ~0): the pairs move to Hertz–Mindlin contacts, what
// the bonded-pair exclusion avoids computing while the bonds are intact.
void BM_AllBondsBroken(benchmark::State& s) {
  run_steps(s, {"bond.tensile_strength=1e-3", "bond.compressive_strength=1e-3", "bond.shear_strength=1e-3"});
}

// The contact kernels on the compressed granular ball (no bonds, no plate): the full
// Hertz–Mindlin law, without rolling friction, without any tangential law.
// The ball starts at rest, so the energy error's reference, E_kin(0) + |work| (docs/physics.md
// "Stability"), is zero and the first energy sample would abort the run: the check is off here.
const std::vector<std::string> free_ball = {"plate=null", "numerics.energy_tolerance=1e300"};
void BM_Contacts(benchmark::State& s) { run_steps(s, free_ball, false); }
void BM_ContactsNoRolling(benchmark::State& s) {
  std::vector<std::string> set = free_ball;
  set.insert(set.end(), no_rolling.begin(), no_rolling.end());
  run_steps(s, set, false);
}
void BM_ContactsNoFriction(benchmark::State& s) {
  std::vector<std::string> set = free_ball;
  set.insert(set.end(), no_friction.begin(), no_friction.end());
  run_steps(s, set, false);
}

#define DEMBREAK_BENCH(fn) BENCHMARK(fn)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime()
DEMBREAK_BENCH(BM_Paper);
DEMBREAK_BENCH(BM_NoRolling);
DEMBREAK_BENCH(BM_NoFriction);
DEMBREAK_BENCH(BM_Gravity);
DEMBREAK_BENCH(BM_NoPlate);
DEMBREAK_BENCH(BM_EnergyEveryStep);
DEMBREAK_BENCH(BM_AllBondsBroken);
DEMBREAK_BENCH(BM_Contacts);
DEMBREAK_BENCH(BM_ContactsNoRolling);
DEMBREAK_BENCH(BM_ContactsNoFriction);

BENCHMARK_MAIN();
