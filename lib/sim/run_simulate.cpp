#include "sim/run_simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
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
  engine.run(progress, [&](const SnapshotView& s) {
    if (snapshots) (*snapshots)(s);
  });
  auto provenance = make_provenance("simulate", request.command_line, &scene);
  provenance.parameters["threads"] = setup.threads;
  provenance.parameters["neighbor_skin"] = setup.neighbor_skin;
  write_impact(request.output, engine, setup, provenance, terms);
  if (snapshots) snapshots->finish();

  SimulateReport r;
  r.steps = engine.steps();
  r.steps_planned = engine.steps_planned();
  r.bonds = static_cast<std::int64_t>(engine.bond_pairs().size() / 2);
  r.broken_tension = engine.broken(FailureMode::tension);
  r.broken_compression = engine.broken(FailureMode::compression);
  r.broken_shear = engine.broken(FailureMode::shear);
  r.time_step = engine.time_step();
  r.max_energy_error = engine.max_energy_error();
  return r;
}

}  // namespace dembreak
