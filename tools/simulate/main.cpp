// simulate SCENE assembly.h5 --velocity V --angle DEG -o impact.h5: one oblique impact
// (docs/tools/simulate.md). The CLI only; the run is run_simulate() in lib/sim.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/progress.hpp"
#include "cli/tool.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "sim/loading.hpp"
#include "sim/run_simulate.hpp"

using namespace dembreak;

int main(int argc, char** argv) {
  // OpenMP threads wait passively (sleep) at barriers unless the user chose otherwise: spinning
  // threads on shared cores made two threads 4-12x slower than one (bench/README.md "Threads"),
  // while passive waiting cost 10 % on an idle machine. libgomp reads the variable when it is
  // loaded, before main, so the process re-executes itself once with it set.
  if (!std::getenv("OMP_WAIT_POLICY") && std::getenv("DEMBREAK_REEXEC") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    setenv("DEMBREAK_REEXEC", "1", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run with the default policy
  }
  unsetenv("DEMBREAK_REEXEC");
  cli::Tool tool("simulate", "Oblique impact of a bonded assembly on a rigid plate (EBPM bonds, Hertz-Mindlin contacts)");
  tool.add_scene_options();
  SimulateRequest request;
  ImpactSetup& setup = request.setup;
  double velocity = std::nan(""), angle = std::nan(""), end_time = std::nan("");
  bool explain = false, timings = false;
  setup.threads = omp_get_num_procs();
  auto& app = tool.app();
  tool.add_input("assembly", request.assembly, "assembly.h5 from bond (or hand-written: /particles/{position,radius})");
  tool.add_output_option("impact.h5 to write");
  app.add_option("--velocity", velocity,
                 "Impact speed v (m/s), >= 0; 0 only when the assembly carries velocities; none for a loading scene");
  app.add_option("--angle", angle, "Impact angle theta from the plate (degrees), in (0, 90]; none for a loading scene");
  app.add_option("--end-time", end_time, "End time (s) after first contact [default: numerics.end_time]");
  app.add_option("--threads", setup.threads, "OpenMP threads; results are bitwise identical for any count")
      ->capture_default_str();
  app.add_option("--snapshots", setup.snapshots,
                 "States written for ParaView (<stem>.pvd + <stem>_snapshots/*.vtu), evenly in time")
      ->capture_default_str();
  app.add_option("--neighbor-skin", setup.neighbor_skin, "Verlet skin as a fraction of the smallest radius")
      ->capture_default_str();
  app.add_flag("--explain", explain, "Print which physics terms the scene enables, and why, on stderr");
  app.add_flag("--timings", timings, "Print where the stepping time went (wall clock per part of a step) on stderr");
  app.add_option("--checkpoint", request.checkpoint,
                 "Checkpoint FILE, written atomically every --checkpoint-interval; if FILE exists the run "
                 "resumes from it; removed when the run has finished");
  app.add_option("--checkpoint-interval", request.checkpoint_interval,
                 "Simulated time (s) between checkpoints")
      ->capture_default_str();
  app.add_option("--restart", request.restart, "Resume from this checkpoint FILE (of the same scene, assembly, "
                                               "velocity and angle); results equal an uninterrupted run bit for bit");
  tool.also_creates_folder([&] {  // SnapshotWriter's <stem>_snapshots/, checked before the run
    const std::filesystem::path out(tool.output());
    return setup.snapshots > 0 ? (out.parent_path() / (out.stem().string() + "_snapshots")).string() : std::string();
  });

  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = tool.load_scene();
    // A loading scene (docs/scene.md `loading`) is a platen test; any other scene an impact.
    if (scene.loading && !(std::isnan(velocity) && std::isnan(angle)))
      throw InputError("--velocity, --angle: a loading scene (" + scene.source + ": loading.type \"" +
                       scene.loading->type + "\") takes no impact");
    if (!scene.loading && (std::isnan(velocity) || std::isnan(angle)))
      throw InputError("--velocity and --angle are required for an impact scene");
    if (scene.loading) velocity = angle = 90;  // not used: passes the impact checks below
    if (!std::isfinite(velocity) || velocity < 0)
      throw InputError("--velocity: must be a finite number >= 0, got " + num(velocity));
    if (!(angle > 0 && angle <= 90)) throw InputError("--angle: must be in (0, 90] degrees, got " + num(angle));
    if (!std::isnan(end_time) && !(end_time > 0 && std::isfinite(end_time)))
      throw InputError("--end-time: must be > 0, got " + num(end_time));
    if (setup.threads < 1) throw InputError("--threads: must be >= 1, got " + std::to_string(setup.threads));
    if (setup.snapshots < 0) throw InputError("--snapshots: must be >= 0, got " + std::to_string(setup.snapshots));
    if (!(setup.neighbor_skin > 0)) throw InputError("--neighbor-skin: must be > 0, got " + num(setup.neighbor_skin));
    if (!(request.checkpoint_interval > 0 && std::isfinite(request.checkpoint_interval)))
      throw InputError("--checkpoint-interval: must be > 0 s, got " + num(request.checkpoint_interval));
    if (!request.restart.empty() && !std::filesystem::exists(request.restart))
      throw InputError("--restart: " + request.restart + ": no such file");
    setup.velocity = velocity;
    setup.angle_deg = angle;
    setup.end_time = std::isnan(end_time) ? scene.numerics.end_time : end_time;
    request.output = tool.output();
    request.command_line = tool.command_line();
    if (explain)
      request.explain = [&](const std::string& text) {
        std::cerr << "simulate: physics terms of scene " << scene.name << ":\n" << text;
      };
    cli::StderrProgress progress("simulate");
    request.progress = progress.callback();
    if (scene.loading) {
      const LoadingReport lr = run_loading(scene, request);
      if (timings) std::cerr << "simulate: stepping time by part:\n" << step_times_table(lr.times, lr.steps);
      return cli::summary("simulate", loading_summary(lr, cli::seconds_since(start)));
    }
    const SimulateReport r = run_simulate(scene, request);
    if (timings)
      std::cerr << "simulate: stepping time by part (" << thousands(r.steps - r.resumed_at_step) << " steps):\n"
                << step_times_table(r.times, r.steps - r.resumed_at_step);
    if (!r.ignored_checkpoint.empty())
      std::cerr << "simulate: warning: started at t = 0: " << r.ignored_checkpoint << "\n";
    if (r.resumed_at_step > 0)
      std::cerr << "simulate: resumed from a checkpoint at step " << thousands(r.resumed_at_step) << "\n";
    const double seconds = cli::seconds_since(start);
    const auto m = static_cast<double>(r.bonds);
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s steps of %.3g s, broken bonds %s tension / %s compression / %s shear of %s, energy error "
                  "%.2g, %.1f s (%.3g bond-steps/s)",
                  thousands(r.steps).c_str(), r.time_step, thousands(r.broken_tension).c_str(),
                  thousands(r.broken_compression).c_str(), thousands(r.broken_shear).c_str(),
                  thousands(r.bonds).c_str(), r.max_energy_error, seconds, m * static_cast<double>(r.steps) / seconds);
    cli::summary("simulate", text);
  });
}
