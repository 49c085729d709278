#include "analysis/strength.hpp"

#include <cmath>
#include <numbers>

#include "analysis/analysis_files.hpp"
#include "analysis/damage.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/hdf5.hpp"
#include "io/json_io.hpp"
#include "io/provenance.hpp"

namespace dembreak {

StrengthResult measure_strength(const ForceSeries& s, const Specimen& g, const std::string& origin) {
  const std::size_t n = s.time.size();
  if (n < 2) throw InputError(origin + ": /loading/time: needs at least 2 samples, has " + std::to_string(n));
  const std::pair<const char*, const std::vector<double>*> series[] = {
      {"/loading/displacement", &s.displacement}, {"/loading/force_top", &s.force_top}, {"/loading/force_bottom", &s.force_bottom}};
  for (const auto& [name, v] : series)
    if (v->size() != n)
      throw InputError(origin + ": " + name + ": must have " + std::to_string(n) + " entries (as /loading/time), has " +
                       std::to_string(v->size()));
  for (const auto& [name, v] : std::initializer_list<std::pair<const char*, const std::vector<double>*>>{
           {"/loading/time", &s.time}, series[0], series[1], series[2]})
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite((*v)[i]))
        throw InputError(origin + ": " + name + ": must be finite, got " + num((*v)[i]) + " at index " + std::to_string(i));
  if (g.type != "uniaxial" && g.type != "brazilian")
    throw InputError(origin + ": attribute loading_type: must be \"uniaxial\" or \"brazilian\", got \"" + g.type + "\"");
  for (const auto& [name, v] : {std::pair{"specimen_diameter", g.diameter}, std::pair{"specimen_length", g.length},
                                std::pair{"platen_gap", g.platen_gap}})
    if (!(v > 0) || !std::isfinite(v)) throw InputError(origin + ": attribute " + std::string(name) + ": must be finite and > 0, got " + num(v));

  StrengthResult r;
  auto force = [&](std::size_t i) { return 0.5 * (s.force_top[i] + s.force_bottom[i]); };
  for (std::size_t i = 0; i < n; ++i)
    if (force(i) > r.peak_force) {
      r.peak_force = force(i);
      r.peak_index = i;
    }
  if (!(r.peak_force > 0)) throw InputError(origin + ": /loading/force_top, /loading/force_bottom: the platens never carried a force (peak 0 N)");
  const std::size_t k = r.peak_index;
  r.peak_time = s.time[k];
  r.peak_displacement = s.displacement[k];
  r.strain_at_peak = r.peak_displacement / g.platen_gap;
  r.force_top_at_peak = s.force_top[k];
  r.force_bottom_at_peak = s.force_bottom[k];
  r.force_imbalance_at_peak = std::abs(s.force_top[k] - s.force_bottom[k]) / r.peak_force;
  r.strength = g.type == "uniaxial" ? r.peak_force / (std::numbers::pi * g.diameter * g.diameter / 4)
                                    : 2 * r.peak_force / (std::numbers::pi * g.diameter * g.length);
  // δ_50: the first crossing of F_peak / 2 on the way up (linear between samples: exact for a
  // piecewise-linear record).
  const double half = 0.5 * r.peak_force;
  std::size_t j = 0;
  while (j < k && force(j) < half) ++j;
  if (j == 0) {
    r.displacement_at_half_peak = s.displacement[0];
  } else {
    const double f0 = force(j - 1), f1 = force(j);
    const double w = (half - f0) / (f1 - f0);
    r.displacement_at_half_peak = s.displacement[j - 1] + w * (s.displacement[j] - s.displacement[j - 1]);
  }
  if (r.displacement_at_half_peak > 0) {
    r.secant_stiffness = half / r.displacement_at_half_peak;
    if (g.type == "uniaxial")
      r.secant_modulus = (half / (std::numbers::pi * g.diameter * g.diameter / 4)) / (r.displacement_at_half_peak / g.platen_gap);
  }
  r.final_force_fraction = force(n - 1) / r.peak_force;
  return r;
}

namespace {

double require_attr(const H5Reader& in, const std::string& name) {
  const auto v = in.attr_f64(name);
  if (!v) throw InputError(in.path() + ": attribute " + name + ": missing (a test file of simulate with a loading scene has it)");
  return *v;
}

}  // namespace

nlohmann::json run_measure_strength(const std::string& path, const std::string& output, const std::string& command_line) {
  const H5Reader in(path);
  for (const char* d : {"/loading/time", "/loading/displacement", "/loading/force_top", "/loading/force_bottom"})
    if (!in.has(d)) throw InputError(path + ": dataset " + std::string(d) + ": missing (written by simulate for a loading scene)");
  ForceSeries s;
  s.time = in.read_f64("/loading/time");
  s.displacement = in.read_f64("/loading/displacement");
  s.force_top = in.read_f64("/loading/force_top");
  s.force_bottom = in.read_f64("/loading/force_bottom");
  Specimen g;
  const auto type = in.attr_string("loading_type");
  if (!type) throw InputError(path + ": attribute loading_type: missing (a test file of simulate with a loading scene has it)");
  g.type = *type;
  g.diameter = require_attr(in, "specimen_diameter");
  g.length = require_attr(in, "specimen_length");
  g.platen_gap = require_attr(in, "platen_gap");
  const StrengthResult r = measure_strength(s, g, path);

  const ImpactState state = read_impact_state(in);
  const auto modes = read_failure_mode(in, state.bond_count());
  const BondCounts bonds = count_bonds(state.intact, modes);

  nlohmann::json j = {
      {"type", g.type},
      {"specimen",
       {{"diameter", g.diameter}, {"length", g.length}, {"platen_gap", g.platen_gap}, {"particles", state.particle_count()}}},
      {"strength_name", g.type == "uniaxial" ? "UCS" : "BTS"},
      {"strength", r.strength},
      {"peak_force", r.peak_force},
      {"peak_time", r.peak_time},
      {"peak_displacement", r.peak_displacement},
      {"strain_at_peak", r.strain_at_peak},
      {"force_top_at_peak", r.force_top_at_peak},
      {"force_bottom_at_peak", r.force_bottom_at_peak},
      {"force_imbalance_at_peak", r.force_imbalance_at_peak},
      {"displacement_at_half_peak", r.displacement_at_half_peak},
      {"secant_stiffness", r.secant_stiffness},
      {"secant_modulus", r.secant_modulus ? nlohmann::json(*r.secant_modulus) : nlohmann::json(nullptr)},
      {"final_force_fraction", r.final_force_fraction},
      {"samples", s.time.size()},
  };
  j["bonds"] = {{"initial", bonds.initial}, {"broken", bonds.broken}, {"tension", bonds.tension},
                {"compression", bonds.compression}, {"shear", bonds.shear}};
  auto opt = [&](const char* name) { auto v = in.attr_f64(name); return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  const auto stop = in.attr_string("stop_reason");
  j["stop_reason"] = stop ? nlohmann::json(*stop) : nlohmann::json(nullptr);
  // A test that stopped before its force dropped may not have reached its peak.
  j["peak_reached"] = stop ? nlohmann::json(*stop == "force_drop") : nlohmann::json(nullptr);
  j["platen_speed"] = opt("platen_speed");
  j["time_step"] = opt("time_step");
  auto prov = make_provenance("measure-strength", command_line, nullptr);
  prov.parameters["test_file"] = path;
  for (const char* name : {"scene_name", "scene_sha256"})
    if (auto v = in.attr_string(name)) prov.parameters[name] = *v;
  if (auto seed = in.attr_int("seed")) prov.parameters["seed"] = *seed;
  j["provenance"] = prov.to_json();
  write_json_atomic(output, j);
  return j;
}

}  // namespace dembreak
