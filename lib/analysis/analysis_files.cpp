#include "analysis/analysis_files.hpp"

#include <cmath>
#include <cstring>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/sha256.hpp"
#include "core/validate.hpp"

namespace dembreak {
namespace {

template <class T>
void append_bytes(std::string& buf, const T* data, std::size_t count) {
  const auto old = buf.size();
  buf.resize(old + count * sizeof(T));
  if (count) std::memcpy(buf.data() + old, data, count * sizeof(T));
}

std::string where(const H5Reader& in, const std::string& dataset) { return in.path() + ": dataset " + dataset; }

void require(const H5Reader& in, const std::string& dataset, const std::string& why) {
  if (!in.has(dataset)) throw InputError(where(in, dataset) + ": missing (" + why + ")");
}

DatasetRef ref(const H5Reader& in, const std::string& dataset, std::string item = "") {
  return {in.path(), dataset, std::move(item)};
}

double require_attr(const H5Reader& in, const std::string& name) {
  const auto v = in.attr_f64(name);
  if (!v) throw InputError(in.path() + ": attribute " + name + ": missing (written by fit-ellipsoid)");
  if (!std::isfinite(*v) || !(*v > 0)) throw InputError(in.path() + ": attribute " + name + ": must be > 0, got " + num(*v));
  return *v;
}

/// A 1-D `dataset` with one entry per item of the upstream file (`count` `items` in `upstream`).
void require_length(const H5Reader& in, const std::string& dataset, std::int64_t count, const std::string& upstream,
                    const std::string& items, const std::string& hint) {
  const auto shape = in.shape(dataset);
  if (shape.size() != 1 || static_cast<std::int64_t>(shape[0]) != count)
    throw InputError(where(in, dataset) + ": has " + (shape.empty() ? std::string("no") : std::to_string(shape[0])) +
                     " entries but " + upstream + " has " + std::to_string(count) + " " + items + " (" + hint + ")");
}

/// The upstream digest recorded in `in` must match the one recomputed from the upstream file.
void check_digest(const H5Reader& in, const std::string& attr, const std::string& expected, const std::string& upstream) {
  if (const auto got = in.attr_string(attr); got && *got != expected)
    throw InputError(in.path() + ": attribute " + attr + ": comes from a different " + upstream + " (recorded " +
                     got->substr(0, 12) + "…, " + upstream + " has " + expected.substr(0, 12) + "…)");
}

void check_masses(const H5Reader& in, const std::string& dataset, const std::vector<double>& got,
                  const std::vector<double>& expected, const std::string& upstream) {
  for (std::size_t k = 0; k < got.size(); ++k)
    if (!(std::abs(got[k] - expected[k]) <= 1e-9 * std::abs(expected[k])))
      throw InputError(where(in, dataset) + ": fragment " + std::to_string(k) + " has mass " + num(got[k]) + " but " +
                       num(expected[k]) + " in " + upstream + " (files from different runs?)");
}

}  // namespace

ImpactState read_impact_state(const H5Reader& in) {
  in.require_kind("an impact.h5 from simulate", {"simulate"});
  ImpactState s;
  s.path = in.path();
  s.position = in.read_vec3("/particles/position");
  const auto n = static_cast<std::int64_t>(s.position.size());
  require_finite(ref(in, "/particles/position"), s.position);
  s.radius = in.read_f64("/particles/radius", n);
  require_positive(ref(in, "/particles/radius"), s.radius);
  s.mass = in.read_f64("/particles/mass", n);
  require_positive(ref(in, "/particles/mass"), s.mass);

  const std::string bond_state = "an impact file needs the bond state written by simulate";
  require(in, "/bonds/particles", bond_state);
  require(in, "/bonds/intact", bond_state);
  s.pairs = in.read_int("/bonds/particles", -1, 2);
  const auto m = static_cast<std::int64_t>(s.pairs.size() / 2);
  const auto flags = in.read_int("/bonds/intact", m);
  require_in_range(ref(in, "/bonds/intact"), flags, 0, 1, "0 or 1");
  s.intact.assign(flags.begin(), flags.end());
  require_pairs(ref(in, "/bonds/particles", "bond"), s.pairs, n, "particle");

  std::string buf;
  const std::uint64_t counts[2] = {static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(m)};
  append_bytes(buf, counts, 2);
  for (const auto& p : s.position) append_bytes(buf, p.data(), 3);
  append_bytes(buf, s.radius.data(), s.radius.size());
  append_bytes(buf, s.mass.data(), s.mass.size());
  append_bytes(buf, s.pairs.data(), s.pairs.size());
  append_bytes(buf, s.intact.data(), s.intact.size());
  s.digest = sha256_hex(buf);
  return s;
}

Vec3Array read_initial_position(const H5Reader& in, std::size_t n) {
  require(in, "/initial/position", "l0 is the size of the intact body at t = 0, written by simulate");
  auto x = in.read_vec3("/initial/position", static_cast<std::int64_t>(n));
  require_finite(ref(in, "/initial/position"), x);
  return x;
}

std::vector<std::int8_t> read_failure_mode(const H5Reader& in, std::size_t m) {
  require(in, "/bonds/failure_mode", "the bond counts by failure mode need it");
  const auto v = in.read_int("/bonds/failure_mode", static_cast<std::int64_t>(m));
  require_in_range(ref(in, "/bonds/failure_mode"), v, 0, 3, "0 intact, 1 tension, 2 compression or 3 shear");
  return std::vector<std::int8_t>(v.begin(), v.end());
}

ImpactCase read_impact_case(const H5Reader& in) {
  ImpactCase c;
  c.velocity = in.attr_f64("velocity");
  c.angle_deg = in.attr_f64("angle_deg");
  c.end_time = in.attr_f64("end_time");
  return c;
}

nlohmann::json analysis_scene(const H5Reader& in, const std::vector<std::string>& overrides) {
  nlohmann::json scene = nlohmann::json::object();
  if (const auto text = in.attr_string("scene")) {
    try {
      scene = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(in.path() + ": attribute scene: not valid JSON: " + e.what());
    }
    if (!scene.is_object()) throw InputError(in.path() + ": attribute scene: must be a JSON object");
  }
  for (const auto& o : overrides) {
    if (o.rfind("analysis.", 0) != 0 && o.rfind("master_curve.", 0) != 0)
      throw InputError("override " + o + ": only analysis.* and master_curve.* keys shape the analysis");
    apply_override(scene, o);
  }
  return scene;
}

std::string fragments_digest(const std::vector<std::int64_t>& fragment) {
  std::string buf;
  append_bytes(buf, fragment.data(), fragment.size());
  return sha256_hex(buf);
}

FragmentsData read_fragments(const H5Reader& in, const ImpactState& impact) {
  in.require_kind("a fragments.h5 from label-fragments", {"label-fragments"});
  FragmentsData f;
  f.path = in.path();
  const auto n = static_cast<std::int64_t>(impact.particle_count());
  require_length(in, "/particles/fragment", n, impact.path, "particles", "fragments of a different impact file?");
  check_digest(in, "impact_digest", impact.digest, "impact file " + impact.path);
  f.fragment = in.read_int("/particles/fragment", n);
  f.mass = in.read_f64("/fragments/mass");
  const auto count = static_cast<std::int64_t>(f.mass.size());
  f.particle_count = in.read_int("/fragments/particle_count", count);
  require_in_range(ref(in, "/particles/fragment"), f.fragment, 0, count - 1,
                   "a fragment id in [0, " + std::to_string(count) + ")");
  std::vector<double> mass(f.mass.size(), 0.0);
  std::vector<std::int64_t> members(f.mass.size(), 0);
  for (std::size_t i = 0; i < f.fragment.size(); ++i) {
    const auto id = f.fragment[i];
    mass[static_cast<std::size_t>(id)] += impact.mass[i];
    members[static_cast<std::size_t>(id)] += 1;
  }
  for (std::size_t k = 0; k < members.size(); ++k)
    if (members[k] != f.particle_count[k])
      throw InputError(where(in, "/fragments/particle_count") + ": fragment " + std::to_string(k) + " lists " +
                       std::to_string(f.particle_count[k]) + " particles but /particles/fragment gives it " +
                       std::to_string(members[k]));
  check_masses(in, "/fragments/mass", f.mass, mass, impact.path);
  f.digest = fragments_digest(f.fragment);
  return f;
}

SizesData read_sizes(const H5Reader& in, const FragmentsData& fragments, const ImpactState& impact) {
  in.require_kind("a sizes.h5 from fit-ellipsoid", {"fit-ellipsoid"});
  SizesData s;
  s.path = in.path();
  const auto count = static_cast<std::int64_t>(fragments.count());
  require_length(in, "/sizes/D2", count, fragments.path, "fragments", "sizes of a different fragments file?");
  check_digest(in, "impact_digest", impact.digest, "impact file " + impact.path);
  check_digest(in, "fragments_digest", fragments.digest, "fragments file " + fragments.path);
  s.semi_axes = in.read_vec3("/sizes/semi_axes", count);
  require_finite(ref(in, "/sizes/semi_axes"), s.semi_axes);
  s.d1 = in.read_f64("/sizes/D1", count);
  require_positive(ref(in, "/sizes/D1"), s.d1);
  s.d2 = in.read_f64("/sizes/D2", count);
  require_positive(ref(in, "/sizes/D2"), s.d2);
  s.mass = in.read_f64("/sizes/mass", count);
  check_masses(in, "/sizes/mass", s.mass, fragments.mass, fragments.path);
  s.alpha = require_attr(in, "alpha");
  s.l0 = require_attr(in, "l0");
  s.method = in.attr_string("method").value_or("");
  return s;
}

}  // namespace dembreak
