#pragma once
// Platen tests of a bonded cylinder (docs/scene.md `loading`; the paper's Appendix A): two rigid
// platens of the scene's plate material approach each other at loading.platen_speed each after a
// linear ramp (displacement control), no gravity.
//   uniaxial:  the cylinder's axis z is the loading axis; the platens, normal to z, touch the
//              outermost spheres of its end faces at t = 0;
//   brazilian: the cylinder is turned about y so that its axis lies along x (x' = z, z' = −x); the
//              platens, normal to z, touch its curved surface at t = 0.
// The run stops when the mean platen force has dropped below loading.stop_force_fraction of its
// peak (counted only once a bond has broken: before that the specimen is elastic and a drop is a
// seating transient), at loading.max_strain, or at numerics.end_time when the scene sets it.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/scene.hpp"
#include "sim/assembly.hpp"
#include "sim/engine.hpp"
#include "sim/model.hpp"
#include "sim/run_simulate.hpp"
#include "sim/wall.hpp"

namespace dembreak {

/// What a platen test starts from: the particles at rest in the test's frame, the bonds, the walls
/// "bottom" (index 0, normal +z) and "top" (index 1, normal −z), and the initial platen gap.
struct LoadingModel {
  Particles particles;
  BondSet bonds;
  std::vector<PlanarWall> walls;
  TimeStepBounds bounds;
  double platen_gap = 0;  // m, top − bottom platen at t = 0
};

/// The set-up of a loading scene (InputError when the scene has no loading block).
LoadingModel make_loading(const Scene& scene, const Assembly& assembly);

/// The /loading series.
struct LoadingRecord {
  std::vector<double> time, displacement, force_top, force_bottom;
  double peak_force = 0;   // largest ½ (F_top + F_bottom) over the samples, N
  double peak_displacement = 0;
  std::string stop_reason;  // "force_drop", "max_strain" or "end_time"
};

/// Drives `engine` (built from make_loading's walls) until a stop rule fires, sampling every
/// `params.output_interval` from t = 0 and at the last step. `end_time`: a further stop (s;
/// infinity for none). `snapshot` receives `snapshots` states evenly in time up to the time of
/// max_strain, and the final state; `on_sample` is called at every sample (tests that measure
/// the particles' state along the record).
LoadingRecord run_platens(Engine& engine, const LoadingParams& params, double platen_gap, double end_time,
                          int snapshots = 0, const ProgressFn& progress = {},
                          const std::function<void(const SnapshotView&)>& snapshot = {},
                          const std::function<void(const Engine&)>& on_sample = {});

/// The time at which the platens' approach reaches `approach` (each platen at speed v after a ramp t_r:
/// approach(t) = 2 travel(t)).
double time_of_approach(const LoadingParams& params, double approach);

struct LoadingRequest {
  std::string assembly, output, command_line;
  RunOptions run;                   // threads, snapshots, neighbor skin (end_time is set here)
  std::optional<double> end_time;   // --end-time: overrides numerics.end_time as a further stop
  std::function<void(const std::string&)> explain;  // called with the physics-terms text, when set
  ProgressFn progress;
};

struct LoadingReport {
  std::int64_t steps = 0, bonds = 0, samples = 0;
  std::int64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;
  double time_step = 0, max_energy_error = 0, end_time = 0;
  double peak_force = 0, peak_strain = 0, platen_gap = 0;
  std::string stop_reason;
  StepTimes times;  // where the stepping time went (wall clock)
};

/// `simulate SCENE assembly.h5 -o test.h5` for a loading scene: reads the assembly, runs the test,
/// writes test.h5 (docs/file-formats.md) and its snapshots atomically.
LoadingReport run_loading(const Scene& scene, const LoadingRequest& request);

/// The same from simulate's request (its assembly, output, command line, threads, snapshots,
/// skin, explain and progress; `request.setup.end_time` is the further stop, infinity for none;
/// velocity and angle are not used).
LoadingReport run_loading(const Scene& scene, const SimulateRequest& request);

/// simulate's summary line for a platen test.
std::string loading_summary(const LoadingReport& report, double seconds);

}  // namespace dembreak
