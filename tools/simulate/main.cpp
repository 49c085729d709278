// simulate SCENE assembly.h5 --velocity V --angle DEG -o impact.h5: one oblique impact (DESIGN §2, §4).
#include <omp.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/progress.hpp"
#include "cli/tool.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "sim/engine.hpp"
#include "sim/impact_file.hpp"

using namespace dembreak;

int main(int argc, char** argv) {
  cli::Tool tool("simulate", "Oblique impact of a bonded assembly on a rigid plate (EBPM bonds, Hertz-Mindlin contacts)");
  tool.add_scene_options();
  std::string assembly_path;
  ImpactSetup setup;
  double velocity = std::nan(""), angle = std::nan(""), end_time = std::nan("");
  bool explain = false;
  setup.threads = omp_get_num_procs();
  auto& app = tool.app();
  tool.add_input("assembly", assembly_path, "assembly.h5 from bond (or hand-written: /particles/{position,radius})");
  tool.add_output_option("impact.h5 to write");
  app.add_option("--velocity", velocity, "Impact speed v (m/s), >= 0; 0 only when the assembly carries velocities")
      ->required();
  app.add_option("--angle", angle, "Impact angle theta from the plate (degrees), in (0, 90]")->required();
  app.add_option("--end-time", end_time, "End time (s) after first contact [default: numerics.end_time]");
  app.add_option("--threads", setup.threads, "OpenMP threads; results are bitwise identical for any count")
      ->capture_default_str();
  app.add_option("--snapshots", setup.snapshots,
                 "States written for ParaView (<stem>.pvd + <stem>_snapshots/*.vtu), evenly in time")
      ->capture_default_str();
  app.add_option("--neighbor-skin", setup.neighbor_skin, "Verlet skin as a fraction of the smallest radius")
      ->capture_default_str();
  app.add_flag("--explain", explain, "Print which physics terms the scene enables, and why, on stderr");
  tool.also_creates_folder([&] {  // SnapshotWriter's <stem>_snapshots/, checked before the run
    const std::filesystem::path out(tool.output());
    return setup.snapshots > 0 ? (out.parent_path() / (out.stem().string() + "_snapshots")).string() : std::string();
  });

  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    Scene scene = tool.load_scene();
    if (!std::isfinite(velocity) || velocity < 0)
      throw InputError("--velocity: must be a finite number >= 0, got " + num(velocity));
    if (!(angle > 0 && angle <= 90)) throw InputError("--angle: must be in (0, 90] degrees, got " + num(angle));
    if (!std::isnan(end_time) && !(end_time > 0 && std::isfinite(end_time)))
      throw InputError("--end-time: must be > 0, got " + num(end_time));
    if (setup.threads < 1) throw InputError("--threads: must be >= 1, got " + std::to_string(setup.threads));
    if (setup.snapshots < 0) throw InputError("--snapshots: must be >= 0, got " + std::to_string(setup.snapshots));
    if (!(setup.neighbor_skin > 0)) throw InputError("--neighbor-skin: must be > 0, got " + num(setup.neighbor_skin));
    setup.velocity = velocity;
    setup.angle_deg = angle;
    setup.end_time = std::isnan(end_time) ? scene.numerics.end_time : end_time;
    const Assembly assembly = read_assembly(assembly_path, scene);
    if (velocity == 0 && !assembly.has_velocities)
      throw InputError("--velocity: 0 is allowed only when " + assembly_path +
                       " carries /particles/velocity or /particles/angular_velocity");

    Engine engine(scene, assembly, setup);
    if (explain) std::cerr << "simulate: physics terms of scene " << scene.name << ":\n" << engine.explain();
    std::optional<SnapshotWriter> snapshots;
    if (setup.snapshots > 0) snapshots.emplace(tool.output());
    {
      cli::StderrProgress progress("simulate");
      const auto run_start = std::chrono::steady_clock::now();
      const auto planned = static_cast<double>(engine.steps_planned());
      auto report = [&](double fraction, const std::string& detail) {
        char rate[64];
        std::snprintf(rate, sizeof rate, ", %.3g steps/s", fraction * planned / std::max(cli::seconds_since(run_start), 1e-9));
        progress.update(fraction, detail + rate);
      };
      engine.run(report, [&](const SnapshotView& s) {
        if (snapshots) (*snapshots)(s);
      });
    }
    auto provenance = make_provenance("simulate", tool.command_line(), &scene);
    if (assembly.seed) provenance.parameters["seed"] = *assembly.seed;  // the packing's, not the scene's
    provenance.parameters["threads"] = setup.threads;
    provenance.parameters["neighbor_skin"] = setup.neighbor_skin;
    if (snapshots) snapshots->finish();  // before impact.h5: make keys on impact.h5 alone
    write_impact(tool.output(), engine, setup, provenance);
    const double seconds = cli::seconds_since(start);
    const auto m = static_cast<double>(engine.bond_pairs().size() / 2);
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s steps of %.3g s, broken bonds %s tension / %s compression / %s shear of %s, energy error "
                  "%.2g, %.1f s (%.3g bond-steps/s)",
                  thousands(engine.steps()).c_str(), engine.time_step(),
                  thousands(engine.broken(ebpm::FailureMode::tension)).c_str(),
                  thousands(engine.broken(ebpm::FailureMode::compression)).c_str(),
                  thousands(engine.broken(ebpm::FailureMode::shear)).c_str(),
                  thousands(static_cast<std::int64_t>(m)).c_str(), engine.max_energy_error(), seconds,
                  m * static_cast<double>(engine.steps()) / seconds);
    cli::summary("simulate", text);
  });
}
