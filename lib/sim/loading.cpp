#include "sim/loading.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/bond_network.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"
#include "sim/explain.hpp"
#include "sim/impact_file.hpp"

namespace dembreak {
namespace {

/// The Brazilian set-up's rotation about y by +90°: the cylinder axis z goes onto x.
Vec3 axis_onto_x(const Vec3& v) { return Vec3(v.z(), v.y(), -v.x()); }

}  // namespace

LoadingModel make_loading(const Scene& scene, const Assembly& a) {
  if (!scene.loading) throw InputError(scene.source + ": loading: missing (not a loading scene)");
  const LoadingParams& l = *scene.loading;
  LoadingModel m;
  Particles& p = m.particles;
  p = make_particles(a, scene.particle.density);
  if (l.type == "brazilian")
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.position[i] = axis_onto_x(p.position[i]);
      p.velocity[i] = axis_onto_x(p.velocity[i]);
      p.angular_velocity[i] = axis_onto_x(p.angular_velocity[i]);
    }
  // The platens touch the outermost sphere surfaces at t = 0 (no initial overlap).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.position[i].z() - p.radius[i]);
    hi = std::max(hi, p.position[i].z() + p.radius[i]);
  }
  m.platen_gap = hi - lo;
  PlanarWall bottom;
  bottom.name = "bottom";
  bottom.point = Vec3(0, 0, lo);
  bottom.normal = Vec3::UnitZ();
  bottom.speed = l.platen_speed;
  bottom.ramp_time = l.ramp_time;
  PlanarWall top = bottom;
  top.name = "top";
  top.point = Vec3(0, 0, hi);
  top.normal = -Vec3::UnitZ();
  m.walls = {bottom, top};
  m.bonds = make_bonds(a, scene.bond, scene.assembly.seed, p.position);
  m.bounds = time_step_bounds(p, m.bonds, scene.particle, scene.bond);
  return m;
}

double time_of_approach(const LoadingParams& l, double approach) {
  // Each platen travels approach / 2: v t² / (2 t_r) during the ramp, v (t − t_r / 2) after it.
  const double d = 0.5 * approach, ramp_travel = 0.5 * l.platen_speed * l.ramp_time;
  if (d <= ramp_travel && l.ramp_time > 0) return std::sqrt(2 * d * l.ramp_time / l.platen_speed);
  return d / l.platen_speed + 0.5 * l.ramp_time;
}

LoadingRecord run_platens(Engine& e, const LoadingParams& l, double gap, double end_time, int snapshots,
                          const ProgressFn& progress, const std::function<void(const SnapshotView&)>& snapshot,
                          const std::function<void(const Engine&)>& on_sample) {
  LoadingRecord r;
  const double max_approach = l.max_strain * gap;
  const double t_strain = time_of_approach(l, max_approach);
  const double dt = e.time_step();
  auto sample = [&] {
    const double top = e.wall_force(1), bottom = e.wall_force(0);
    r.time.push_back(e.time());
    r.displacement.push_back(e.wall_travel(0) + e.wall_travel(1));
    r.force_top.push_back(top);
    r.force_bottom.push_back(bottom);
    const double f = 0.5 * (top + bottom);
    if (f > r.peak_force) {
      r.peak_force = f;
      r.peak_displacement = r.displacement.back();
    }
    if (on_sample) on_sample(e);
    return f;
  };
  auto broken = [&] {
    return e.broken(FailureMode::tension) + e.broken(FailureMode::compression) + e.broken(FailureMode::shear);
  };
  int next_snap = 0;
  auto snapshot_time = [&](int k) { return snapshots <= 1 ? 0.0 : t_strain * k / (snapshots - 1); };
  auto emit_due = [&](bool last) {
    if (!snapshot) return;
    while (next_snap < snapshots && e.time() >= snapshot_time(next_snap) - 0.5 * dt && !last) {
      snapshot(e.snapshot_view());
      ++next_snap;
    }
    if (last) snapshot(e.snapshot_view());
  };
  sample();
  emit_due(false);
  double next_sample = l.output_interval;
  auto last_report = std::chrono::steady_clock::now();
  for (;;) {
    e.step();
    const double t = e.time();
    const double approach = e.wall_travel(0) + e.wall_travel(1);
    std::string stop;
    if (approach >= max_approach) stop = "max_strain";
    if (t >= end_time - 0.5 * dt) stop = "end_time";
    bool sampled = false;
    double f = 0;
    if (t >= next_sample - 0.5 * dt || !stop.empty()) {
      f = sample();
      sampled = true;
      while (next_sample <= t + 0.5 * dt) next_sample += l.output_interval;
    }
    if (sampled && stop.empty() && broken() > 0 && f < l.stop_force_fraction * r.peak_force) stop = "force_drop";
    if (!stop.empty()) {
      if (!sampled) sample();
      r.stop_reason = stop;
      emit_due(true);
      break;
    }
    emit_due(false);
    if (progress && std::chrono::steady_clock::now() - last_report > std::chrono::milliseconds(500)) {
      last_report = std::chrono::steady_clock::now();
      const double fraction = std::min(1.0, std::max(approach / max_approach, std::isfinite(end_time) ? t / end_time : 0.0));
      progress(fraction, "strain " + format_number("%.3g", approach / gap) + ", force " +
                             format_number("%.4g", 0.5 * (e.wall_force(0) + e.wall_force(1))) + " N (peak " +
                             format_number("%.4g", r.peak_force) + " N), broken " + thousands(broken()) + ", step " +
                             thousands(e.steps()));
    }
  }
  return r;
}

LoadingReport run_loading(const Scene& scene, const LoadingRequest& rq) {
  if (!scene.loading) throw InputError(scene.source + ": loading: missing (not a loading scene)");
  const LoadingParams& l = *scene.loading;
  const Assembly assembly = read_assembly(rq.assembly, scene);
  LoadingModel model = make_loading(scene, assembly);
  const double end_time = rq.end_time ? *rq.end_time : scene.numerics.end_time;  // infinity: none
  RunOptions run = rq.run;
  // The engine's own clock limit (its step budget and progress): the time of max_strain, or the
  // end time when that comes first.
  run.end_time = std::min(end_time, time_of_approach(l, l.max_strain * model.platen_gap));
  const double gap = model.platen_gap;
  Engine engine(engine_config(scene, run), model.bounds, std::move(model.particles), std::move(model.bonds),
                std::move(model.walls));
  const std::string terms = explain(engine.terms(), scene, engine.bond_pairs().size() / 2);
  if (rq.explain) rq.explain(terms);
  H5Writer out(rq.output);  // fails early (exit 2) when the output folder does not exist
  std::optional<SnapshotWriter> snapshots;
  if (run.snapshots > 0) snapshots.emplace(rq.output);
  const LoadingRecord rec = run_platens(engine, l, gap, end_time, run.snapshots, rq.progress, [&](const SnapshotView& s) {
    if (snapshots) (*snapshots)(s);
  });

  auto prov = make_provenance("simulate", rq.command_line, &scene);
  prov.parameters["threads"] = run.threads;
  prov.parameters["neighbor_skin"] = run.neighbor_skin;
  prov.write(out);
  out.attr("loading_type", l.type);
  out.attr("specimen_diameter", scene.assembly.diameter);
  out.attr("specimen_length", scene.assembly.height);
  out.attr("platen_gap", gap);
  out.attr("platen_speed", l.platen_speed);
  out.attr("stop_reason", rec.stop_reason);
  out.attr("time_step", engine.time_step());
  out.attr("time_step_bond", engine.time_step_bounds().bond);
  out.attr("time_step_rotational", engine.time_step_bounds().rotational);
  out.attr("time_step_rayleigh", engine.time_step_bounds().rayleigh);
  out.attr("end_time", engine.time());
  out.attr("steps", engine.steps());
  out.attr("max_energy_error", engine.max_energy_error());
  out.attr("neighbor_rebuilds", engine.neighbor_rebuilds());
  out.attr("physics_terms", terms);

  out.write_f64("/loading/time", rec.time);
  out.write_f64("/loading/displacement", rec.displacement);
  out.write_f64("/loading/force_top", rec.force_top);
  out.write_f64("/loading/force_bottom", rec.force_bottom);

  const Engine& e = engine;
  write_run_state(out, e);
  if (snapshots) snapshots->finish();  // before test.h5: make keys on test.h5 alone
  out.commit();

  LoadingReport rep;
  rep.steps = e.steps();
  rep.bonds = static_cast<std::int64_t>(e.bond_pairs().size() / 2);
  rep.samples = static_cast<std::int64_t>(rec.time.size());
  rep.broken_tension = e.broken(FailureMode::tension);
  rep.broken_compression = e.broken(FailureMode::compression);
  rep.broken_shear = e.broken(FailureMode::shear);
  rep.time_step = e.time_step();
  rep.max_energy_error = e.max_energy_error();
  rep.end_time = e.time();
  rep.peak_force = rec.peak_force;
  rep.peak_strain = rec.peak_displacement / gap;
  rep.platen_gap = gap;
  rep.stop_reason = rec.stop_reason;
  rep.times = e.step_times();
  return rep;
}

LoadingReport run_loading(const Scene& scene, const SimulateRequest& request) {
  LoadingRequest rq;
  rq.assembly = request.assembly;
  rq.output = request.output;
  rq.command_line = request.command_line;
  rq.run = request.setup;  // the RunOptions part
  rq.end_time = request.setup.end_time;
  rq.explain = request.explain;
  rq.progress = request.progress;
  return run_loading(scene, rq);
}

std::string loading_summary(const LoadingReport& r, double seconds) {
  char text[512];
  std::snprintf(text, sizeof text,
                "peak platen force %.4g N at strain %.3g (stopped: %s), %s steps of %.3g s, broken bonds %s tension / %s "
                "compression / %s shear of %s, energy error %.2g, %.1f s",
                r.peak_force, r.peak_strain, r.stop_reason.c_str(), thousands(r.steps).c_str(), r.time_step,
                thousands(r.broken_tension).c_str(), thousands(r.broken_compression).c_str(),
                thousands(r.broken_shear).c_str(), thousands(r.bonds).c_str(), r.max_energy_error, seconds);
  return text;
}

}  // namespace dembreak
