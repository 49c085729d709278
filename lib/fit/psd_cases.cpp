#include "fit/psd_cases.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/json_io.hpp"

namespace dembreak::fit {
namespace {

std::string describe(const nlohmann::json& v) {
  if (v.is_null()) return "null (a NaN, or a value its producer did not have)";
  if (v.is_string()) return "a string " + v.dump();
  if (v.is_boolean()) return "a boolean " + v.dump();
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return v.dump();
}

double number(const nlohmann::json& psd, const std::string& file, const char* key) {
  if (!psd.contains(key)) throw InputError(file + ": " + key + ": missing");
  const auto& v = psd.at(key);
  if (!v.is_number()) throw InputError(file + ": " + key + ": must be a number, got " + describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(file + ": " + key + ": must be finite, got " + num(x));
  return x;
}

void require(bool ok, const std::string& file, const char* key, const char* what, double value) {
  if (!ok) throw InputError(file + ": " + key + ": " + what + ", got " + num(value));
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

}  // namespace

PsdCase case_from_psd(const nlohmann::json& psd, const std::string& file, bool need_size, bool need_impact_number) {
  if (!psd.is_object()) throw InputError(file + ": must be a JSON object (a psd.json from size-distribution)");
  if (const auto p = psd.find("provenance"); p != psd.end() && p->is_object()) {
    // Another dembreak tool's JSON (master-curve.json) is refused; other writers (scripts) pass.
    const auto t = p->find("tool");
    if (t != p->end() && t->is_string() && t->get<std::string>() != "size-distribution") {
      const std::string tool = t->get<std::string>();
      for (const char* other : {"pack", "bond", "simulate", "label-fragments", "fit-ellipsoid", "fit-master-curve"})
        if (tool == other)
          throw InputError(file + ": provenance.tool: is \"" + tool + "\", not \"size-distribution\" (give psd.json files)");
    }
  }
  PsdCase c;
  c.impact.file = file;
  c.impact.velocity = number(psd, file, "velocity");
  require(c.impact.velocity > 0, file, "velocity", "must be > 0 (m/s)", c.impact.velocity);
  c.impact.angle_deg = number(psd, file, "angle_deg");
  require(c.impact.angle_deg > 0 && c.impact.angle_deg <= 90, file, "angle_deg", "must be in (0, 90]", c.impact.angle_deg);
  c.impact.breakage_ratio = number(psd, file, "breakage_ratio");
  require(c.impact.breakage_ratio >= 0 && c.impact.breakage_ratio <= 1, file, "breakage_ratio", "must be in [0, 1]",
          c.impact.breakage_ratio);
  if (psd.contains("damage_ratio") && !psd.at("damage_ratio").is_null()) {  // null: no bonds (psd.schema.json)
    c.impact.damage_ratio = number(psd, file, "damage_ratio");
    require(*c.impact.damage_ratio >= 0 && *c.impact.damage_ratio <= 1, file, "damage_ratio", "must be in [0, 1]",
            *c.impact.damage_ratio);
  }
  if (need_size || psd.contains("particle_size")) {
    c.particle_size = number(psd, file, "particle_size");
    require(*c.particle_size > 0, file, "particle_size", "must be > 0 (m)", *c.particle_size);
  }
  if (need_impact_number || psd.contains("impact_number")) {
    c.impact_number = number(psd, file, "impact_number");
    require(*c.impact_number >= 1 && std::floor(*c.impact_number) == *c.impact_number, file, "impact_number",
            "must be an integer >= 1", *c.impact_number);
  }
  return c;
}

namespace {
std::optional<std::string> scene_sha256(const nlohmann::json& psd) {
  const auto p = psd.find("provenance");
  if (p == psd.end() || !p->is_object()) return std::nullopt;
  const auto s = p->find("scene_sha256");
  if (s == p->end() || !s->is_string()) return std::nullopt;
  return s->get<std::string>();
}
}  // namespace

PsdInputs read_psd_files(const std::vector<std::string>& paths, std::optional<double> size_override,
                         std::optional<double> impact_number_override) {
  if (paths.empty()) throw InputError("no psd.json files given: pass one per impact case (normal and oblique)");
  if (size_override && !(*size_override > 0 && std::isfinite(*size_override)))
    throw ParameterError("size", "x: must be > 0 (m), got " + num(*size_override));
  if (impact_number_override &&
      !(*impact_number_override >= 1 && std::floor(*impact_number_override) == *impact_number_override))
    throw ParameterError("impact_number", "k: must be an integer >= 1, got " + num(*impact_number_override));
  PsdInputs in;
  std::string size_from, k_from, scene_from, scene_sha;
  // Every input must agree with the first on a constant of Eq. 26 (x or k).
  auto agree = [](double& value, std::string& from, double got, const std::string& path, const char* key,
                  const char* unit, const char* what) {
    if (from.empty()) {
      value = got, from = path;
    } else if (!same(value, got)) {
      throw InputError(path + ": " + key + ": " + num(got) + unit + " differs from " + num(value) + unit + " in " + from +
                       "; Eq. 26 needs one " + what + " for all cases to fit them together");
    }
  };
  for (const auto& path : paths) {
    const auto doc = read_json(path);
    const PsdCase c = case_from_psd(doc, path, !size_override, !impact_number_override);
    // One master curve is one material and body: every case must descend from the same scene file
    // (provenance.scene_sha256, recorded when the impact named its scene).
    if (const auto sha = scene_sha256(doc)) {
      if (scene_from.empty()) {
        scene_sha = *sha, scene_from = path;
      } else if (*sha != scene_sha) {
        throw InputError(path + ": provenance.scene_sha256: comes from another scene (" + sha->substr(0, 12) +
                         "…) than " + scene_from + " (" + scene_sha.substr(0, 12) + "…)");
      }
    }
    in.cases.push_back(c.impact);
    if (!size_override) agree(in.size, size_from, *c.particle_size, path, "particle_size", " m", "size x: give one size");
    if (!impact_number_override)
      agree(in.impact_number, k_from, *c.impact_number, path, "impact_number", "", "k: give one impact number");
  }
  if (size_override) in.size = *size_override;
  if (impact_number_override) in.impact_number = *impact_number_override;
  return in;
}

}  // namespace dembreak::fit
