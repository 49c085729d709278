// A platen test of a tiny packed cylinder (data/scenes/ucs-tiny.json: about 200 spheres, ~1 s),
// packed and bonded by the pack and bond tools and run by run_loading, read back from test.h5 and
// checked against independent numbers: the platen approach against the ramp-then-constant
// kinematics, the sampling grid, the platen gap against the packing's extent, the force balance of
// the two platens at the peak (quasi-static: within 5 %), the stop on the force drop, the energy
// balance with the platens' work booked, and its order in the time step with rolling friction; and
// the Brazilian set-up's rotation of the axis onto x.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include "io/hdf5.hpp"
#include "sim/loading.hpp"

using namespace dembreak;

namespace {

const std::string scene_file = std::string(DEMBREAK_SOURCE_DIR) + "/data/scenes/ucs-tiny.json";

/// A temporary folder removed at exit.
struct TempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("dembreak-loading-" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// pack + bond of ucs-tiny into the temporary folder (once).
const std::string& assembly_file() {
  static const TempDir temp;
  static const std::string path = [] {
    const auto& dir = temp.path;
    const std::string bin = DEMBREAK_BIN_DIR;
    const std::string p = (dir / "p.h5").string(), a = (dir / "a.h5").string();
    const std::string cmd = bin + "/pack " + scene_file + " -o " + p + " >/dev/null 2>&1 && " + bin + "/bond " + scene_file +
                            " " + p + " -o " + a + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("pack/bond of ucs-tiny failed: " + cmd);
    return a;
  }();
  return path;
}

struct TestRun {
  LoadingReport report;
  std::vector<double> time, displacement, top, bottom;
  Vec3Array initial;
  std::vector<double> radius;
  double gap = 0, max_energy_error = 0, work = 0, time_step = 0;
  double final_balance = 0;  // |E_total(end) − E_total(0)| / work(end)
  std::string stop;
};

TestRun run(const std::vector<std::string>& overrides, const std::string& name) {
  const Scene scene = load_scene(scene_file, overrides);
  LoadingRequest rq;
  rq.assembly = assembly_file();
  rq.output = (std::filesystem::path(assembly_file()).parent_path() / (name + ".h5")).string();
  rq.command_line = "loading_cylinder";
  TestRun r;
  r.report = run_loading(scene, rq);
  const H5Reader in(rq.output);
  r.time = in.read_f64("/loading/time");
  r.displacement = in.read_f64("/loading/displacement");
  r.top = in.read_f64("/loading/force_top");
  r.bottom = in.read_f64("/loading/force_bottom");
  r.initial = in.read_vec3("/initial/position");
  r.radius = in.read_f64("/particles/radius");
  r.gap = *in.attr_f64("platen_gap");
  r.max_energy_error = *in.attr_f64("max_energy_error");
  r.time_step = *in.attr_f64("time_step");
  r.stop = *in.attr_string("stop_reason");
  r.work = in.read_f64("/energy/work").back();
  const auto total = in.read_f64("/energy/total");
  r.final_balance = std::abs(total.back() - total.front()) / r.work;
  return r;
}

const TestRun& uniaxial() {
  static const TestRun r = run({}, "uniaxial");
  return r;
}

}  // namespace

TEST(LoadingCylinder, UniaxialKinematicsForceBalanceAndStop) {
  const Scene scene = load_scene(scene_file);
  const LoadingParams& l = *scene.loading;
  const TestRun& r = uniaxial();
  const std::size_t n = r.time.size();
  ASSERT_GT(n, 50u);
  ASSERT_EQ(r.displacement.size(), n);
  // Samples at the steps nearest k · output_interval (the last at the stopping step).
  for (std::size_t k = 0; k + 1 < n; ++k) ASSERT_LE(std::abs(r.time[k] - k * l.output_interval), 0.5 * r.time_step * (1 + 1e-9)) << k;
  // Approach = 2 × each platen's travel: v t² / t_r in the ramp, 2 v (t − t_r / 2) after it.
  for (std::size_t k = 0; k < n; ++k) {
    const double t = r.time[k];
    const double want = t < l.ramp_time ? l.platen_speed * t * t / l.ramp_time : 2 * l.platen_speed * (t - 0.5 * l.ramp_time);
    ASSERT_NEAR(r.displacement[k], want, 1e-12 * r.displacement.back()) << k;
  }
  // The platens touch the outermost spheres at t = 0: the gap is the packing's z extent.
  double lo = 1, hi = -1;
  for (std::size_t i = 0; i < r.radius.size(); ++i) {
    lo = std::min(lo, r.initial[i].z() - r.radius[i]);
    hi = std::max(hi, r.initial[i].z() + r.radius[i]);
  }
  EXPECT_DOUBLE_EQ(r.gap, hi - lo);
  EXPECT_LE(r.gap, scene.assembly.height);
  EXPECT_LT(r.top[0] + r.bottom[0], 1e-9);  // touching, not pressing (rounding of the contact)
  // Peak of the mean force; quasi-static: the platens agree within 5 % there (acceptance bound).
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (r.top[i] + r.bottom[i] > r.top[k] + r.bottom[k]) k = i;
  const double peak = 0.5 * (r.top[k] + r.bottom[k]);
  EXPECT_DOUBLE_EQ(r.report.peak_force, peak);
  EXPECT_LT(std::abs(r.top[k] - r.bottom[k]) / peak, 0.05) << r.top[k] << " vs " << r.bottom[k];
  // Stopped once the force fell below half the peak, after bonds broke, before max_strain.
  EXPECT_EQ(r.stop, "force_drop");
  EXPECT_LT(0.5 * (r.top[n - 1] + r.bottom[n - 1]), l.stop_force_fraction * peak);
  EXPECT_GT(r.report.broken_tension + r.report.broken_compression + r.report.broken_shear, 0);
  EXPECT_LT(r.displacement.back(), l.max_strain * r.gap);
  // Energy: the platens do positive work and the balance holds (the scene aborts at 0.05).
  EXPECT_GT(r.work, 0);
  EXPECT_LT(r.max_energy_error, 0.01);
}

TEST(LoadingCylinder, BrazilianTurnsTheAxisOntoX) {
  const TestRun& u = uniaxial();
  const TestRun b = run({"loading.type=brazilian"}, "brazilian");
  ASSERT_EQ(b.initial.size(), u.initial.size());
  double lo = 1, hi = -1;
  for (std::size_t i = 0; i < u.initial.size(); ++i) {
    // x' = z, y' = y, z' = −x of the uniaxial test's (unrotated) positions.
    ASSERT_EQ(b.initial[i].x(), u.initial[i].z());
    ASSERT_EQ(b.initial[i].y(), u.initial[i].y());
    ASSERT_EQ(b.initial[i].z(), -u.initial[i].x());
    lo = std::min(lo, u.initial[i].x() - u.radius[i]);
    hi = std::max(hi, u.initial[i].x() + u.radius[i]);
  }
  EXPECT_DOUBLE_EQ(b.gap, hi - lo);  // the packing's extent across a diameter
  EXPECT_LE(b.gap, load_scene(scene_file).assembly.diameter);
  EXPECT_GT(b.report.peak_force, 0);
}

// The energy balance is second order in Δt with rolling friction. At a platen the rolling torque
// flips with ω nearly every step; a trapezoid in −τ·ω with ω predicted from the previous step's
// torque booked its work to first order (measured on this test: error 0.012 at ξ 0.1, 0.0054 at
// ξ 0.05, ratio 2.2). Booked as velocity Verlet applies it (engine gather_kick), the error falls
// 4× when Δt halves. Unbreakable bonds, so that the two runs differ only in Δt.
TEST(LoadingCylinder, RollingFrictionWorkIsBookedToSecondOrder) {
  const std::vector<std::string> base = {"loading.type=brazilian", "loading.max_strain=0.01", "bond.tensile_strength=6e9",
                                         "bond.shear_strength=6e9", "bond.compressive_strength=3e10"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    return extra;
  };
  const TestRun coarse = run(with({"numerics.time_step_factor=0.1"}), "rolling-coarse");
  const TestRun fine = run(with({"numerics.time_step_factor=0.05"}), "rolling-fine");
  EXPECT_EQ(coarse.report.broken_tension + coarse.report.broken_compression + coarse.report.broken_shear, 0);
  EXPECT_GT(coarse.work, 0);
  // Second order: 4× (measured 4.4); first order would be 2×. The bound sits between.
  EXPECT_GT(coarse.max_energy_error / fine.max_energy_error, 3.0) << coarse.max_energy_error << " vs " << fine.max_energy_error;
  // 10× below the first-order booking's 0.012 at ξ 0.1 (measured 6.2e-4).
  EXPECT_LT(coarse.max_energy_error, 1.2e-3);
  // Without rolling friction nothing is first order to begin with: at the end the balance holds
  // to 1e-7 of the work (measured 3e-9; its largest relative error, 1.3e-4, comes in the ramp,
  // where the work is still tiny, and falls 4× per halving of Δt too).
  const TestRun plain = run(with({"numerics.time_step_factor=0.1", "contact.particle_particle.rolling_friction=0",
                                  "contact.particle_plate.rolling_friction=0"}),
                            "rolling-none");
  EXPECT_LT(plain.final_balance, 1e-7);
}
