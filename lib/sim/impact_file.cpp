#include "sim/impact_file.hpp"

#include <cstdio>
#include <filesystem>

#include "core/bond_network.hpp"
#include "io/hdf5.hpp"
#include "io/vtu.hpp"

namespace dembreak {
namespace {
template <class T, class F>
std::vector<double> column(const std::vector<T>& samples, F field) {
  std::vector<double> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(static_cast<double>(field(s)));
  return out;
}
}  // namespace

void write_run_state(H5Writer& out, const Engine& e) {
  out.write_vec3("/particles/position", e.position());
  out.write_f64("/particles/radius", e.radius());
  out.write_f64("/particles/mass", e.mass());
  out.write_vec3("/particles/velocity", e.velocity());
  out.write_vec3("/particles/angular_velocity", e.angular_velocity());
  out.write_f64("/particles/damage_ratio", particle_damage_ratio(e.radius().size(), e.bond_pairs(), e.intact()));
  out.write_vec3("/initial/position", e.initial_position());

  out.write_i64("/bonds/particles", e.bond_pairs(), 2);
  out.write_f64("/bonds/radius", e.bond_radius());
  out.write_f64("/bonds/length", e.bond_length());
  out.write_u8("/bonds/intact", e.intact());
  out.write_i8("/bonds/failure_mode", e.failure_mode());
  out.write_f64("/bonds/break_time", e.break_time());
  out.write_f64("/bonds/stress_ratio", e.stress_ratio());

  const auto& en = e.energy();
  out.write_f64("/energy/time", column(en, [](const EnergySample& s) { return s.time; }));
  out.write_f64("/energy/kinetic", column(en, [](const EnergySample& s) { return s.kinetic; }));
  out.write_f64("/energy/bond", column(en, [](const EnergySample& s) { return s.bond; }));
  out.write_f64("/energy/contact", column(en, [](const EnergySample& s) { return s.contact; }));
  out.write_f64("/energy/dissipated", column(en, [](const EnergySample& s) { return s.dissipated; }));
  out.write_f64("/energy/work", column(en, [](const EnergySample& s) { return s.work; }));
  out.write_f64("/energy/total", column(en, [](const EnergySample& s) { return s.total; }));

  const auto& h = e.history();
  out.write_f64("/history/time", column(h, [](const HistorySample& s) { return s.time; }));
  out.write_f64("/history/broken_tension", column(h, [](const HistorySample& s) { return s.broken_tension; }));
  out.write_f64("/history/broken_compression", column(h, [](const HistorySample& s) { return s.broken_compression; }));
  out.write_f64("/history/broken_shear", column(h, [](const HistorySample& s) { return s.broken_shear; }));
  out.write_f64("/history/contacts", column(h, [](const HistorySample& s) { return s.contacts; }));
}

void write_impact(const std::string& path, const Engine& e, const ImpactSetup& setup, const Provenance& provenance,
                  const std::string& physics_terms) {
  H5Writer out(path);
  provenance.write(out);
  out.attr("time_step", e.time_step());
  out.attr("time_step_bond", e.time_step_bounds().bond);
  out.attr("time_step_rotational", e.time_step_bounds().rotational);
  out.attr("time_step_rayleigh", e.time_step_bounds().rayleigh);
  out.attr("velocity", setup.velocity);
  out.attr("angle_deg", setup.angle_deg);
  out.attr("end_time", e.time());
  out.attr("steps", e.steps());
  out.attr("max_energy_error", e.max_energy_error());
  out.attr("neighbor_rebuilds", e.neighbor_rebuilds());
  out.attr("physics_terms", physics_terms);

  write_run_state(out, e);
  out.write_f64("/history/plate_force", column(e.history(), [](const HistorySample& s) { return s.plate_force; }));
  out.commit();
}

SnapshotWriter::SnapshotWriter(const std::string& impact_path) {
  std::filesystem::path p(impact_path);
  const std::string stem = p.stem().string();
  dir_name_ = stem + "_snapshots";
  dir_ = (p.parent_path() / dir_name_).string();
  pvd_ = (p.parent_path() / (stem + ".pvd")).string();
  std::filesystem::create_directories(dir_);
}

void SnapshotWriter::operator()(const SnapshotView& s) {
  char name[64];
  std::snprintf(name, sizeof name, "state_%04zu.vtu", steps_.size());
  const std::size_t n = s.position.size(), m = s.intact.size();
  std::vector<VtkArray> points = {{"radius", 1, s.radius}, {"velocity", 3, {}}, {"angular_velocity", 3, {}},
                                  {"damage_ratio", 1, particle_damage_ratio(n, s.bond_pairs, s.intact)}};
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      points[1].values.push_back(s.velocity[i][k]);
      points[2].values.push_back(s.angular_velocity[i][k]);
    }
  std::vector<VtkArray> cells = {{"intact", 1, {}}, {"failure_mode", 1, {}}, {"stress_ratio", 1, s.stress_ratio}};
  for (std::size_t b = 0; b < m; ++b) {
    cells[0].values.push_back(s.intact[b]);
    cells[1].values.push_back(s.failure_mode[b]);
  }
  write_vtu((std::filesystem::path(dir_) / name).string(), s.position, s.bond_pairs, points, cells);
  steps_.emplace_back(s.time, dir_name_ + "/" + name);
}

void SnapshotWriter::finish() { write_pvd(pvd_, steps_); }

std::vector<double> SnapshotWriter::times() const {
  std::vector<double> t;
  for (const auto& s : steps_) t.push_back(s.first);
  return t;
}

void SnapshotWriter::restore(const std::vector<double>& times) {
  steps_.clear();
  for (std::size_t k = 0; k < times.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "state_%04zu.vtu", k);
    steps_.emplace_back(times[k], dir_name_ + "/" + name);
  }
}

}  // namespace dembreak
