#include "sim/run_simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "core/errors.hpp"
#include "io/provenance.hpp"
#include "sim/explain.hpp"
#include "sim/impact_file.hpp"

namespace dembreak {

SimulateReport run_simulate(const Scene& scene, const SimulateRequest& request) {
  const ImpactSetup& setup = request.setup;
  const Assembly assembly = read_assembly(request.assembly, scene);
  if (setup.velocity == 0 && !assembly.has_velocities)
    throw InputError("an impact velocity of 0 is allowed only when " + request.assembly +
                     " carries /particles/velocity or /particles/angular_velocity");
  Engine engine = impact_engine(scene, assembly, setup);
  const std::string terms = explain(engine.terms(), scene, engine.bond_pairs().size() / 2);
  if (request.explain) request.explain(terms);
  std::optional<SnapshotWriter> snapshots;
  if (setup.snapshots > 0) snapshots.emplace(request.output);
  // Progress with the step rate: fraction × planned steps per second of running.
  const auto run_start = std::chrono::steady_clock::now();
  const auto planned = static_cast<double>(engine.steps_planned());
  ProgressFn progress;
  if (request.progress)
    progress = [&](double fraction, const std::string& detail) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
      char rate[64];
      std::snprintf(rate, sizeof rate, ", %.3g steps/s", fraction * planned / std::max(seconds, 1e-9));
      request.progress(fraction, detail + rate);
    };
  // Resume from a checkpoint: the set-up above, then the saved dynamic state.
  SimulateReport r;
  const std::string resume = !request.restart.empty() ? request.restart
                             : (!request.checkpoint.empty() && std::filesystem::exists(request.checkpoint))
                                 ? request.checkpoint
                                 : std::string();
  auto resume_from = [&](const std::string& file) {
    const H5Reader in(file);
    const auto kind = in.attr_string("kind");
    if (!kind || *kind != "simulate checkpoint")
      throw InputError(file + ": not a simulate checkpoint (root attribute kind)");
    for (auto [name, value] : {std::pair{"velocity", setup.velocity}, {"angle_deg", setup.angle_deg}}) {
      const auto got = in.attr_f64(name);
      if (!got || *got != value)
        throw InputError(file + ": attribute " + name + ": the checkpoint's run had " +
                         (got ? std::to_string(*got) : std::string("none")) + ", this run " + std::to_string(value));
    }
    const auto sha = in.attr_string("scene_sha256");
    if (!sha || *sha != scene.sha256)
      throw InputError(file + ": attribute scene_sha256: the checkpoint is of another scene file");
    const Vec3Array x0 = engine.initial_position();
    engine.load_state(in, "/state");
    if (engine.initial_position() != x0)
      throw InputError(file + ": dataset /state/particles/initial_position: the checkpoint is of another assembly");
    if (snapshots) snapshots->restore(in.read_f64("/snapshots/time"));
    r.resumed_at_step = engine.steps();
  };
  if (!request.restart.empty()) {
    resume_from(request.restart);  // asked for: a checkpoint that does not fit is an error
  } else if (!resume.empty()) {
    try {  // found: one of another run (a changed scene or assembly) is left and the run starts at t = 0
      resume_from(resume);
    } catch (const InputError& e) {
      r.ignored_checkpoint = e.what();
      engine = impact_engine(scene, assembly, setup);
      if (snapshots) snapshots->restore({});
    }
  }
  auto write_checkpoint = [&] {
    H5Writer out(request.checkpoint);
    out.attr("kind", std::string("simulate checkpoint"));
    out.attr("scene_sha256", scene.sha256);
    out.attr("velocity", setup.velocity);
    out.attr("angle_deg", setup.angle_deg);
    engine.save_state(out, "/state");
    out.write_f64("/snapshots/time", snapshots ? snapshots->times() : std::vector<double>{});
    out.commit();
    ++r.checkpoints;
  };
  double next_checkpoint = engine.time() + request.checkpoint_interval;
  engine.run_until(
      progress,
      [&](const SnapshotView& s) {
        if (snapshots) (*snapshots)(s);
      },
      [&] {
        if (!request.checkpoint.empty() && engine.time() >= next_checkpoint) {
          write_checkpoint();
          next_checkpoint = engine.time() + request.checkpoint_interval;
        }
        return false;
      });
  auto provenance = make_provenance("simulate", request.command_line, &scene);
  if (assembly.seed) provenance.parameters["seed"] = *assembly.seed;  // the packing's, not the scene's
  provenance.parameters["threads"] = setup.threads;
  provenance.parameters["neighbor_skin"] = setup.neighbor_skin;
  if (snapshots) snapshots->finish();  // before impact.h5: make keys on impact.h5 alone
  write_impact(request.output, engine, setup, provenance, terms);
  // The case is done: its checkpoint would only resume a finished run.
  if (!request.checkpoint.empty()) std::filesystem::remove(request.checkpoint);

  r.steps = engine.steps();
  r.steps_planned = engine.steps_planned();
  r.bonds = static_cast<std::int64_t>(engine.bond_pairs().size() / 2);
  r.broken_tension = engine.broken(FailureMode::tension);
  r.broken_compression = engine.broken(FailureMode::compression);
  r.broken_shear = engine.broken(FailureMode::shear);
  r.time_step = engine.time_step();
  r.max_energy_error = engine.max_energy_error();
  r.times = engine.step_times();
  return r;
}

}  // namespace dembreak
