#include "core/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/sha256.hpp"

namespace dembreak {
namespace {

using nlohmann::json;

/// A check on a number: returns an empty string when it holds, else "must be …".
using Check = std::function<std::string(double)>;

Check greater_than(double lo) {
  return [lo](double x) { return x > lo ? "" : "must be > " + num(lo); };
}
Check at_least(double lo) {
  return [lo](double x) { return x >= lo ? "" : "must be >= " + num(lo); };
}
Check in_closed(double lo, double hi) {
  return [lo, hi](double x) {
    return (x >= lo && x <= hi) ? "" : "must be in [" + num(lo) + ", " + num(hi) + "]";
  };
}
Check in_open_closed(double lo, double hi) {
  return [lo, hi](double x) {
    return (x > lo && x <= hi) ? "" : "must be in (" + num(lo) + ", " + num(hi) + "]";
  };
}
Check in_open(double lo, double hi) {
  return [lo, hi](double x) {
    return (x > lo && x < hi) ? "" : "must be in (" + num(lo) + ", " + num(hi) + ")";
  };
}

std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string show(const json& v) {
  // Strings are valid UTF-8 (the parser checks a file, apply_override an override); `replace`
  // keeps a message from throwing should one not be.
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

/// Reads one JSON object, tracking which keys were consumed so that unknown keys are errors.
/// Fills defaults into `out` (the resolved scene).
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, std::string origin, json& out)
      : j_(j), path_(std::move(path)), origin_(std::move(origin)), out_(out) {
    if (!j_.is_object()) fail(path_.empty() ? "the scene" : path_, "must be an object, got " + type_name(j_));
    out_ = json::object();
  }

  [[noreturn]] void fail(const std::string& key_path, const std::string& what) const {
    throw InputError(origin_ + ": " + key_path + ": " + what);
  }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* find(const std::string& key, bool required) {
    seen_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) {
      if (required) fail(key_path(key), "missing");
      return nullptr;
    }
    return &*it;
  }

  double number(const std::string& key, const Check& check, std::optional<double> def = {}) {
    const json* v = find(key, !def);
    double x;
    if (!v) {
      x = *def;
    } else {
      if (!v->is_number()) fail(key_path(key), "must be a number, got " + type_name(*v) + " " + show(*v));
      x = v->get<double>();
    }
    if (!std::isfinite(x)) fail(key_path(key), "must be finite, got " + num(x));
    if (auto msg = check(x); !msg.empty()) fail(key_path(key), msg + ", got " + num(x));
    out_[key] = x;
    return x;
  }

  std::int64_t integer(const std::string& key, std::int64_t lo, std::optional<std::int64_t> def = {}) {
    const json* v = find(key, !def);
    std::int64_t x;
    if (!v) {
      x = *def;
    } else {
      if (!v->is_number_integer()) fail(key_path(key), "must be an integer, got " + type_name(*v) + " " + show(*v));
      x = v->get<std::int64_t>();
    }
    if (x < lo) fail(key_path(key), "must be >= " + std::to_string(lo) + ", got " + std::to_string(x));
    out_[key] = x;
    return x;
  }

  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> def = {}) {
    const json* v = find(key, !def);
    std::string s;
    if (!v) {
      s = *def;
    } else {
      if (!v->is_string()) fail(key_path(key), "must be a string, got " + type_name(*v) + " " + show(*v));
      s = v->get<std::string>();
    }
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      fail(key_path(key), "must be one of " + list + ", got \"" + s + "\"");
    }
    out_[key] = s;
    return s;
  }

  bool boolean(const std::string& key, bool def) {
    const json* v = find(key, false);
    bool b = def;
    if (v) {
      if (!v->is_boolean()) fail(key_path(key), "must be true or false, got " + type_name(*v) + " " + show(*v));
      b = v->get<bool>();
    }
    out_[key] = b;
    return b;
  }

  std::vector<double> numbers(const std::string& key, const Check& check, std::size_t min_count,
                              std::optional<std::vector<double>> def = {}) {
    const json* v = find(key, !def);
    std::vector<double> xs;
    if (!v) {
      xs = *def;
    } else {
      if (!v->is_array()) fail(key_path(key), "must be an array of numbers, got " + type_name(*v));
      for (std::size_t i = 0; i < v->size(); ++i) {
        const json& e = (*v)[i];
        const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
        if (!e.is_number()) fail(p, "must be a number, got " + type_name(e) + " " + show(e));
        xs.push_back(e.get<double>());
      }
    }
    if (xs.size() < min_count)
      fail(key_path(key), "must hold at least " + std::to_string(min_count) + " values, got " + std::to_string(xs.size()));
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
      if (!std::isfinite(xs[i])) fail(p, "must be finite, got " + num(xs[i]));
      if (auto msg = check(xs[i]); !msg.empty()) fail(p, msg + ", got " + num(xs[i]));
    }
    out_[key] = xs;
    return xs;
  }

  /// A nested object; `def_empty` lets an absent section take all its defaults.
  ObjectReader object(const std::string& key, bool def_empty = false) {
    const json* v = find(key, !def_empty);
    static const json empty = json::object();
    return ObjectReader(v ? *v : empty, key_path(key), origin_, out_[key]);
  }

  /// True when the key is present.
  bool has(const std::string& key) const { return j_.contains(key); }
  /// True when the key is present and null.
  bool is_null(const std::string& key) const {
    auto it = j_.find(key);
    return it != j_.end() && it->is_null();
  }
  void take_null(const std::string& key) {
    seen_.insert(key);
    out_[key] = nullptr;
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(key_path(it.key()), "unknown key");
  }

 private:
  const json& j_;
  std::string path_;
  std::string origin_;
  json& out_;
  std::set<std::string> seen_;
};

ContactParams read_contact(ObjectReader r) {
  ContactParams c;
  c.restitution = r.number("restitution", in_closed(0, 1));
  c.static_friction = r.number("static_friction", at_least(0));
  c.rolling_friction = r.number("rolling_friction", at_least(0));
  c.clip_normal_force = r.boolean("clip_normal_force", false);
  r.finish();
  return c;
}

AnalysisParams read_analysis(ObjectReader r) {
  AnalysisParams a;
  a.alpha = r.number("alpha", in_open_closed(0, 1), 0.9);
  a.debris_cut = r.number("debris_cut", greater_than(0), 0.1);
  a.ellipsoid_method = r.choice("ellipsoid_method", {"moments", "surface"}, std::string("moments"));
  r.finish();
  return a;
}

MasterCurveParams read_master_curve(ObjectReader r) {
  MasterCurveParams m;
  m.size = r.number("size", greater_than(0), 0.05);
  m.impact_number = static_cast<int>(r.integer("impact_number", 1, 1));
  r.finish();
  return m;
}

}  // namespace

void apply_override(json& j, const std::string& key_value) {
  const auto eq = key_value.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("override " + key_value + ": expected KEY=VALUE (e.g. numerics.time_step_factor=0.1)");
  const std::string key = key_value.substr(0, eq);
  const std::string text = key_value.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;  // a bare word is a string: --set analysis.ellipsoid_method=surface
  }
  if (!j.is_object())  // a scene file whose top level is not an object: nothing to override in it
    throw InputError("override " + key_value + ": the scene is not a JSON object (its top level is " +
                     std::string(j.type_name()) + ")");
  // A scene is written back as JSON (the provenance of every output), which must be UTF-8: refuse
  // an override that is not, as the parser refuses such a file.
  try {
    (void)json(key_value).dump();
  } catch (const json::type_error&) {
    throw InputError("override " + json(key_value).dump(-1, ' ', false, json::error_handler_t::replace) +
                     ": not valid UTF-8 text");
  }
  json* node = &j;
  std::stringstream ss(key);
  std::string part, walked;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) throw InputError("override " + key_value + ": empty component in key '" + key + "'");
    parts.push_back(part);
  }
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    json& next = (*node)[parts[i]];
    if (next.is_null()) next = json::object();
    if (!next.is_object()) throw InputError("override " + key_value + ": " + walked + " is not an object");
    node = &next;
  }
  (*node)[parts.back()] = value;
}

Scene parse_scene(const json& j, const std::string& origin) {
  Scene s;
  ObjectReader root(j, "", origin, s.resolved);
  s.name = root.choice("name", {});
  if (s.name.empty()) root.fail("name", "must not be empty");
  s.description = root.choice("description", {}, std::string());

  {
    auto r = root.object("assembly");
    auto& a = s.assembly;
    a.shape = r.choice("shape", {"sphere", "cylinder"});
    if (a.shape == "cylinder") {
      if (r.has("radius"))
        r.fail("assembly.radius", "not a key of a cylinder (it has diameter and height), got " + show(j["assembly"]["radius"]));
      a.diameter = r.number("diameter", greater_than(0));
      a.height = r.number("height", greater_than(0));
    } else {
      a.radius = r.number("radius", greater_than(0));
    }
    a.radius_distribution = r.choice("radius_distribution", {"uniform"});
    a.particle_radius_min = r.number("particle_radius_min", greater_than(0));
    a.particle_radius_max = r.number("particle_radius_max", greater_than(0));
    // 0.7405 is the densest packing of equal spheres (FCC): no random packing comes near it.
    a.solid_fraction = r.number("solid_fraction", in_open_closed(0, 0.7405));
    a.seed = static_cast<std::uint64_t>(r.integer("seed", 0));
    if (a.particle_radius_max < a.particle_radius_min)
      r.fail("assembly.particle_radius_max", "must be >= particle_radius_min (" + num(a.particle_radius_min) +
                                                 "), got " + num(a.particle_radius_max));
    if (a.shape == "cylinder") {
      for (const auto& [key, value] : {std::pair{"diameter", a.diameter}, std::pair{"height", a.height}})
        if (value < 2 * a.particle_radius_max)
          r.fail(std::string("assembly.") + key, "the cylinder must hold at least one particle: must be >= 2 particle_radius_max (" +
                                                 num(2 * a.particle_radius_max) + "), got " + num(value));
    } else if (a.radius < a.particle_radius_max) {
      r.fail("assembly.radius", "the assembly must hold at least one particle: must be >= particle_radius_max (" +
                                    num(a.particle_radius_max) + "), got " + num(a.radius));
    }
    r.finish();
  }
  {
    auto r = root.object("particle");
    s.particle.density = r.number("density", greater_than(0));
    s.particle.youngs_modulus = r.number("youngs_modulus", greater_than(0));
    s.particle.poisson_ratio = r.number("poisson_ratio", in_open(-1, 0.5));
    r.finish();
  }
  if (root.is_null("plate")) {
    root.take_null("plate");
  } else {
    auto r = root.object("plate");
    PlateParams p;
    p.youngs_modulus = r.number("youngs_modulus", greater_than(0));
    p.poisson_ratio = r.number("poisson_ratio", in_open(-1, 0.5));
    r.finish();
    s.plate = p;
  }
  {
    auto r = root.object("bond");
    auto& b = s.bond;
    b.youngs_modulus = r.number("youngs_modulus", greater_than(0));
    b.poisson_ratio = r.number("poisson_ratio", in_open(-1, 0.5));
    b.compressive_strength = r.number("compressive_strength", greater_than(0));
    b.tensile_strength = r.number("tensile_strength", greater_than(0));
    b.shear_strength = r.number("shear_strength", greater_than(0));
    b.strength_cov = r.number("strength_cov", in_closed(0, 10), 0.0);
    b.contact_radius_multiplier = r.number("contact_radius_multiplier", in_closed(1, 3));
    b.radius_multiplier = r.number("radius_multiplier", in_open_closed(0, 1));
    b.shear_form_factor = r.number("shear_form_factor", greater_than(0), 10.0 / 9.0);
    b.tensile_stress = r.choice("tensile_stress", {"eq11", "minus_bending", "half_bending"}, std::string("eq11"));
    r.finish();
  }
  {
    auto r = root.object("contact");
    s.particle_particle = read_contact(r.object("particle_particle"));
    s.particle_plate = read_contact(r.object("particle_plate"));
    r.finish();
  }
  if (root.has("loading")) {
    auto r = root.object("loading");
    LoadingParams l;
    l.type = r.choice("type", {"uniaxial", "brazilian"});
    l.platen_speed = r.number("platen_speed", greater_than(0));
    l.ramp_time = r.number("ramp_time", at_least(0));
    l.stop_force_fraction = r.number("stop_force_fraction", in_open(0, 1), 0.5);
    l.max_strain = r.number("max_strain", in_open(0, 1));
    l.output_interval = r.number("output_interval", greater_than(0));
    r.finish();
    if (s.assembly.shape != "cylinder")
      r.fail("loading.type", "a \"" + l.type + "\" test needs assembly.shape \"cylinder\", got \"" + s.assembly.shape + "\"");
    if (!s.plate)
      r.fail("plate", "a loading scene needs the platen material (plate.youngs_modulus, plate.poisson_ratio), got null");
    if (root.has("impact")) r.fail("impact", "a loading scene has no impact sweep: remove the impact block");
    s.loading = l;
  } else {
    auto r = root.object("impact");
    s.impact.velocities = r.numbers("velocities", at_least(0), 1);
    s.impact.angles_deg = r.numbers("angles_deg", in_open_closed(0, 90), 1);
    const auto g = r.numbers("gravity", [](double) { return std::string(); }, 3, std::vector<double>{0, 0, 0});
    if (g.size() != 3) r.fail("impact.gravity", "must hold 3 values, got " + std::to_string(g.size()));
    s.impact.gravity = Vec3(g[0], g[1], g[2]);
    r.finish();
  }
  {
    auto r = root.object("numerics");
    auto& n = s.numerics;
    n.time_step_factor = r.number("time_step_factor", in_open_closed(0, 10));
    if (s.loading && !r.has("end_time"))
      n.end_time = std::numeric_limits<double>::infinity();  // the loading block's stop rules end the run
    else
      n.end_time = r.number("end_time", greater_than(0));
    n.energy_interval = r.number("energy_interval", greater_than(0), 1e-5);
    n.energy_tolerance = r.number("energy_tolerance", greater_than(0), 0.05);
    r.finish();
  }
  s.analysis = read_analysis(root.object("analysis", true));
  s.master_curve = read_master_curve(root.object("master_curve", true));
  root.finish();
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": cannot read scene file: is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  json j;
  try {
    j = json::parse(bytes);
  } catch (const json::exception& e) {  // parse errors and out-of-range numbers (1e999)
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  for (const auto& kv : overrides) {
    try {
      apply_override(j, kv);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  }
  Scene s = parse_scene(j, overrides.empty() ? path : path + " (with overrides)");
  s.source = path;
  s.sha256 = sha256_hex(bytes);
  s.overrides = overrides;
  return s;
}

AnalysisParams parse_analysis(const json& scene, const std::string& origin) {
  json out;
  if (!scene.is_object() || !scene.contains("analysis")) return {};
  return read_analysis(ObjectReader(scene.at("analysis"), "analysis", origin, out));
}

MasterCurveParams parse_master_curve(const json& scene, const std::string& origin) {
  json out;
  if (!scene.is_object() || !scene.contains("master_curve")) return {};
  return read_master_curve(ObjectReader(scene.at("master_curve"), "master_curve", origin, out));
}

}  // namespace dembreak
