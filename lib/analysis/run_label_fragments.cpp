#include <cmath>
#include <filesystem>

#include "analysis/analysis_files.hpp"
#include "analysis/damage.hpp"
#include "analysis/fragments.hpp"
#include "analysis/runs.hpp"
#include "io/provenance.hpp"
#include "io/vtu.hpp"

namespace dembreak {
namespace {

std::vector<double> as_double(const std::vector<std::int64_t>& v) { return {v.begin(), v.end()}; }

VtkArray vec3_array(const std::string& name, const Vec3Array& v) {
  VtkArray a{name, 3, std::vector<double>(3 * v.size())};
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) a.values[3 * i + static_cast<std::size_t>(k)] = v[i][k];
  return a;
}

/// The final state for ParaView: particles with fragment id, radius, velocity, damage ratio;
/// bonds with intact flag, failure mode and break time where the impact file has them.
void write_paraview(const H5Reader& in, const ImpactState& s, const Fragments& f, const std::string& vtu,
                    const std::string& pvd, double time) {
  const auto n = static_cast<std::int64_t>(s.particle_count());
  const auto m = static_cast<std::int64_t>(s.bond_count());
  std::vector<VtkArray> points{{"fragment", 1, as_double(f.fragment)}, {"radius", 1, s.radius}, {"mass", 1, s.mass}};
  if (in.has("/particles/velocity")) points.push_back(vec3_array("velocity", in.read_vec3("/particles/velocity", n)));
  if (in.has("/particles/angular_velocity"))
    points.push_back(vec3_array("angular_velocity", in.read_vec3("/particles/angular_velocity", n)));
  // The per-particle damage ratio simulate stores; Eq. 17 from the bond state when absent.
  points.push_back({"damage_ratio", 1,
                    in.has("/particles/damage_ratio") ? in.read_f64("/particles/damage_ratio", n)
                                                      : particle_damage_ratio(s.particle_count(), s.pairs, s.intact)});
  std::vector<VtkArray> cells{{"intact", 1, std::vector<double>(s.intact.begin(), s.intact.end())}};
  if (in.has("/bonds/failure_mode")) {
    const auto mode = read_failure_mode(in, s.bond_count());
    cells.push_back({"failure_mode", 1, std::vector<double>(mode.begin(), mode.end())});
  }
  if (in.has("/bonds/break_time")) cells.push_back({"break_time", 1, in.read_f64("/bonds/break_time", m)});
  write_vtu(vtu, s.position, s.pairs, points, cells);
  write_pvd(pvd, {{time, std::filesystem::path(vtu).filename().string()}});
}

}  // namespace

LabelReport run_label_fragments(const std::string& impact_path, const std::string& output,
                                const std::string& command_line) {
  const H5Reader in(impact_path);
  const auto state = read_impact_state(in);
  const auto f = label_fragments(state.position, state.mass, state.pairs, state.intact);

  H5Writer out(output);  // checks the output folder before any work is written
  out.write_i64("/particles/fragment", f.fragment);
  out.write_f64("/fragments/mass", f.mass);
  out.write_i64("/fragments/particle_count", f.particle_count);
  out.write_vec3("/fragments/centroid", f.centroid);
  // Members per fragment, CSR: fragment k holds members[offsets[k] .. offsets[k+1]).
  std::vector<std::int64_t> members, offsets{0};
  for (const auto& list : fragment_members(f.fragment, f.count())) {
    members.insert(members.end(), list.begin(), list.end());
    offsets.push_back(static_cast<std::int64_t>(members.size()));
  }
  out.write_i64("/fragments/members", members);
  out.write_i64("/fragments/member_offsets", offsets);

  auto prov = make_provenance("label-fragments", command_line, nullptr);
  prov.parameters["impact_file"] = impact_path;
  prov.write(out);
  copy_scene_attributes(in, out);
  out.attr("impact_digest", state.digest);
  out.attr("particle_count", static_cast<std::int64_t>(state.particle_count()));
  out.attr("bond_count", static_cast<std::int64_t>(state.bond_count()));
  const auto impact_case = read_impact_case(in);
  if (impact_case.velocity) out.attr("velocity", *impact_case.velocity);
  if (impact_case.angle_deg) out.attr("angle_deg", *impact_case.angle_deg);
  if (impact_case.end_time) out.attr("end_time", *impact_case.end_time);

  LabelReport r;
  r.particles = state.particle_count();
  r.bonds = state.bond_count();
  for (auto b : state.intact) r.intact_bonds += b;
  r.fragments = f.count();
  r.singletons = f.singletons();
  double total = 0;
  for (double m : f.mass) total += m;
  r.largest_mass_fraction = f.count() ? f.mass[0] / total : 0.0;
  std::filesystem::path stem(output);
  r.vtu = std::filesystem::path(stem).replace_extension(".vtu").string();
  r.pvd = std::filesystem::path(stem).replace_extension(".pvd").string();
  write_paraview(in, state, f, r.vtu, r.pvd, impact_case.end_time.value_or(0.0));
  out.commit();
  return r;
}

}  // namespace dembreak
