#include <cmath>

#include "analysis/analysis_files.hpp"
#include "analysis/damage.hpp"
#include "analysis/runs.hpp"
#include "analysis/size_distribution.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/json_io.hpp"
#include "io/provenance.hpp"

namespace dembreak {
namespace {

nlohmann::json or_null(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json run_size_distribution(const PsdRequest& rq) {
  const H5Reader impact_in(rq.impact);
  const auto impact = read_impact_state(impact_in);
  const auto modes = read_failure_mode(impact_in, impact.bond_count());
  const H5Reader fragments_in(rq.fragments);
  const auto fragments = read_fragments(fragments_in, impact);
  const H5Reader sizes_in(rq.sizes);
  const auto sizes = read_sizes(sizes_in, fragments, impact);

  const auto scene = analysis_scene(impact_in, rq.overrides);
  auto params = parse_analysis(scene, rq.impact + ": attribute scene");
  const auto master = parse_master_curve(scene, rq.impact + ": attribute scene");
  if (rq.debris_cut) {
    if (!(*rq.debris_cut > 0) || !std::isfinite(*rq.debris_cut))
      throw ParameterError("debris_cut", "must be > 0, got " + num(*rq.debris_cut));
    params.debris_cut = *rq.debris_cut;
  }

  double initial_mass = 0;
  for (double m : impact.mass) initial_mass += m;
  std::vector<double> ratio(sizes.d2.size());
  for (std::size_t k = 0; k < ratio.size(); ++k) ratio[k] = sizes.d2[k] / sizes.l0;
  const auto bonds = count_bonds(impact.intact, modes);
  const auto impact_case = read_impact_case(impact_in);

  nlohmann::json j;
  j["velocity"] = or_null(impact_case.velocity);
  j["angle_deg"] = or_null(impact_case.angle_deg);
  j["particle_size"] = master.size;
  j["impact_number"] = master.impact_number;
  j["time"] = or_null(impact_case.end_time);
  j["initial_mass"] = initial_mass;
  j["l0"] = sizes.l0;
  j["alpha"] = sizes.alpha;
  j["ellipsoid_method"] = sizes.method.empty() ? nlohmann::json(nullptr) : nlohmann::json(sizes.method);
  j["damage_ratio"] = or_null(global_damage_ratio(impact.intact));
  j["debris_cut"] = params.debris_cut;
  j["breakage_ratio"] = breakage_ratio(ratio, sizes.mass, initial_mass, params.debris_cut);
  j["breakage_ratio_at_cut"] = nlohmann::json::array();
  for (double cut : standard_debris_cuts)
    j["breakage_ratio_at_cut"].push_back({{"cut", cut}, {"breakage_ratio", breakage_ratio(ratio, sizes.mass, initial_mass, cut)}});
  j["bonds"] = {{"initial", bonds.initial}, {"broken", bonds.broken}, {"tension", bonds.tension},
                {"compression", bonds.compression}, {"shear", bonds.shear}};
  std::int64_t singletons = 0;
  for (auto c : fragments.particle_count) singletons += c == 1;
  j["fragments"] = {{"count", fragments.count()},
                    {"largest_mass_fraction", fragments.count() ? fragments.mass[0] / initial_mass : 0.0},
                    {"singletons", singletons}};
  j["distribution"] = nlohmann::json::array();
  for (const auto& p : cumulative_undersize(ratio, sizes.mass, initial_mass))
    j["distribution"].push_back({{"size_ratio", p.size_ratio}, {"cumulative_mass_fraction", p.cumulative_mass_fraction}});

  auto prov = make_provenance("size-distribution", rq.command_line, nullptr);
  prov.parameters["impact_file"] = rq.impact;
  prov.parameters["fragments_file"] = rq.fragments;
  prov.parameters["sizes_file"] = rq.sizes;
  prov.parameters["scene_overrides"] = rq.overrides;
  prov.parameters["impact_digest"] = impact.digest;
  for (const char* name : {"scene_name", "scene_sha256"})
    if (auto s = impact_in.attr_string(name)) prov.parameters[name] = *s;
  if (auto seed = impact_in.attr_int("seed")) prov.parameters["seed"] = *seed;
  prov.parameters["velocity"] = j["velocity"];
  prov.parameters["angle_deg"] = j["angle_deg"];
  j["provenance"] = prov.to_json();
  write_json_atomic(rq.output, j);
  return j;
}

}  // namespace dembreak
