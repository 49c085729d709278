// The three analysis tools as library calls on a hand-written impact.h5 with known answers;
// psd.json validated against docs/psd.schema.json; cross-file consistency checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "analysis/runs.hpp"
#include "core/errors.hpp"
#include "io/hdf5.hpp"
#include "io/json_io.hpp"

using namespace dembreak;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string tmp(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("dembreak_analysis_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

constexpr double r = 1e-3;

/// 12 spheres of mass 1. At t = 0 a 3×2×2 block at spacing 2r (moment semi-axes √(43/3) r,
/// √6 r, √6 r, so l0 = 2√6 r √(0.5 (1 + α²))). Finally: a 2×2 square 0–3 (semi-axes √6 r, √6 r, r:
/// D2/l0 = 1), a pair 4–5 and singletons 6–11 (b = r: D2/l0 = 1/√6). 11 bonds, 6 broken
/// (3 tension, 1 compression, 2 shear).
void write_impact(const std::string& path, double mass5 = 1.0, bool bonds = true, std::int64_t bad_index = -1) {
  H5Writer w(path);
  Vec3Array initial, final_pos;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) initial.emplace_back(2 * r * (i - 1), 2 * r * (j - 0.5), 2 * r * (k - 0.5));
  final_pos = {Vec3(0, 0, 0), Vec3(2 * r, 0, 0), Vec3(0, 2 * r, 0), Vec3(2 * r, 2 * r, 0), Vec3(10 * r, 0, 0), Vec3(12 * r, 0, 0)};
  for (int i = 0; i < 6; ++i) final_pos.emplace_back(30 * r * (i + 1), 5 * r, 0);
  std::vector<double> mass(12, 1.0), radius(12, r);
  mass[5] = mass5;
  w.write_vec3("/particles/position", final_pos);
  w.write_vec3("/initial/position", initial);
  w.write_f64("/particles/radius", radius);
  w.write_f64("/particles/mass", mass);
  if (bonds) {
    std::vector<std::int64_t> pairs{0, 1, 1, 3, 3, 2, 2, 0, 4, 5, 1, 4, 5, 6, 6, 7, 8, 9, 10, 11, 3, 8};
    if (bad_index >= 0) pairs[3] = bad_index;
    w.write_i64("/bonds/particles", pairs, 2);
    w.write_u8("/bonds/intact", {1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0});
    w.write_i8("/bonds/failure_mode", {0, 0, 0, 0, 0, 1, 3, 3, 2, 1, 1});
  }
  w.attr("velocity", 40.0);
  w.attr("angle_deg", 60.0);
  w.attr("end_time", 0.002);
  w.attr("scene", std::string(R"({"analysis": {"debris_cut": 0.5}, "master_curve": {"size": 0.04, "impact_number": 2}})"));
  w.commit();
}

/// The subset of JSON Schema docs/psd.schema.json uses: type, required, properties, items, enum,
/// minimum, maximum, exclusiveMinimum, minItems, maxItems. Returns the first violation, "" if none.
std::string validate(const json& v, const json& schema, const std::string& at = "$") {
  if (schema.contains("type")) {
    const auto types = schema["type"].is_array() ? schema["type"] : json::array({schema["type"]});
    bool ok = false;
    for (const auto& t : types) {
      const auto s = t.get<std::string>();
      ok = ok || (s == "object" && v.is_object()) || (s == "array" && v.is_array()) || (s == "string" && v.is_string()) ||
           (s == "number" && v.is_number()) || (s == "integer" && v.is_number_integer()) || (s == "null" && v.is_null()) ||
           (s == "boolean" && v.is_boolean());
    }
    if (!ok) return at + ": type " + schema["type"].dump() + " expected, got " + v.dump();
  }
  if (schema.contains("enum") && std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end())
    return at + ": not in enum: " + v.dump();
  if (v.is_number()) {
    const double x = v.get<double>();
    if (schema.contains("minimum") && x < schema["minimum"].get<double>()) return at + ": below minimum";
    if (schema.contains("maximum") && x > schema["maximum"].get<double>()) return at + ": above maximum";
    if (schema.contains("exclusiveMinimum") && x <= schema["exclusiveMinimum"].get<double>()) return at + ": not above exclusiveMinimum";
  }
  if (v.is_object()) {
    if (schema.contains("required"))
      for (const auto& key : schema["required"])
        if (!v.contains(key.get<std::string>())) return at + ": missing required " + key.get<std::string>();
    if (schema.contains("properties"))
      for (const auto& [key, sub] : schema["properties"].items())
        if (v.contains(key))
          if (auto e = validate(v[key], sub, at + "." + key); !e.empty()) return e;
  }
  if (v.is_array()) {
    if (schema.contains("minItems") && v.size() < schema["minItems"].get<std::size_t>()) return at + ": too few items";
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<std::size_t>()) return at + ": too many items";
    if (schema.contains("items"))
      for (std::size_t i = 0; i < v.size(); ++i)
        if (auto e = validate(v[i], schema["items"], at + "[" + std::to_string(i) + "]"); !e.empty()) return e;
  }
  return "";
}

struct Pipeline {
  std::string impact = tmp("impact.h5"), fragments = tmp("fragments.h5"), sizes = tmp("sizes.h5"), psd = tmp("psd.json");
};

}  // namespace

TEST(AnalysisRuns, HandBuiltImpactKnownAnswers) {
  Pipeline p;
  write_impact(p.impact);
  const auto label = run_label_fragments(p.impact, p.fragments, "test");
  EXPECT_EQ(label.fragments, 8u);
  EXPECT_EQ(label.singletons, 6u);
  EXPECT_DOUBLE_EQ(label.largest_mass_fraction, 4.0 / 12.0);
  EXPECT_TRUE(fs::exists(label.vtu));
  EXPECT_TRUE(fs::exists(label.pvd));

  const auto fit = run_fit_ellipsoid({p.impact, p.fragments, p.sizes, "test", std::nullopt, std::nullopt, {}});
  const double d2_factor = std::sqrt(0.5 * (1 + 0.81));
  EXPECT_NEAR(fit.l0, 2 * std::sqrt(6.0) * r * d2_factor, 1e-15);
  const H5Reader sizes(p.sizes);
  const auto axes = sizes.read_vec3("/sizes/semi_axes", 8);
  EXPECT_NEAR(axes[0][0], std::sqrt(6.0) * r, 1e-15);
  EXPECT_NEAR(axes[0][2], r, 1e-15);
  EXPECT_NEAR(axes[1][0], std::sqrt(6.0) * r, 1e-15);  // the pair: a = √6 r, b = c = r
  EXPECT_NEAR(axes[1][1], r, 1e-15);
  EXPECT_NEAR(sizes.read_f64("/sizes/D1", 8)[0], std::sqrt(0.5 * (24.0 + 4.0)) * r, 1e-15);

  const auto j = run_size_distribution({p.impact, p.fragments, p.sizes, p.psd, "test", std::nullopt, {}});
  EXPECT_EQ(j["velocity"], 40.0);
  EXPECT_EQ(j["angle_deg"], 60.0);
  EXPECT_EQ(j["time"], 0.002);
  EXPECT_EQ(j["particle_size"], 0.04);  // from the scene attribute
  EXPECT_EQ(j["impact_number"], 2);
  EXPECT_EQ(j["debris_cut"], 0.5);
  EXPECT_DOUBLE_EQ(j["initial_mass"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(j["damage_ratio"].get<double>(), 6.0 / 11.0);
  EXPECT_DOUBLE_EQ(j["breakage_ratio"].get<double>(), 8.0 / 12.0);  // pair + singletons at D2/l0 = 1/√6 < 0.5
  EXPECT_EQ(j["bonds"], json({{"initial", 11}, {"broken", 6}, {"tension", 3}, {"compression", 1}, {"shear", 2}}));
  EXPECT_EQ(j["fragments"]["count"], 8);
  EXPECT_EQ(j["fragments"]["singletons"], 6);
  ASSERT_EQ(j["distribution"].size(), 2u);
  EXPECT_NEAR(j["distribution"][0]["size_ratio"].get<double>(), 1 / std::sqrt(6.0), 1e-12);
  EXPECT_DOUBLE_EQ(j["distribution"][0]["cumulative_mass_fraction"].get<double>(), 8.0 / 12.0);
  EXPECT_NEAR(j["distribution"][1]["size_ratio"].get<double>(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["distribution"][1]["cumulative_mass_fraction"].get<double>(), 1.0);
  const double at_cut[6] = {0, 0, 0, 0, 8.0 / 12.0, 8.0 / 12.0};  // 1/√6 = 0.408
  for (std::size_t k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(j["breakage_ratio_at_cut"][k]["breakage_ratio"].get<double>(), at_cut[k]);

  const auto schema = read_json(std::string(DEMBREAK_SOURCE_DIR) + "/docs/psd.schema.json");
  EXPECT_EQ(validate(j, schema), "");
  EXPECT_EQ(validate(read_json(p.psd), schema), "");
  // The validator itself fails on a broken document.
  auto broken = j;
  broken["bonds"].erase("shear");
  EXPECT_NE(validate(broken, schema), "");
  broken = j;
  broken["breakage_ratio"] = 1.5;
  EXPECT_NE(validate(broken, schema), "");

  // Options override the scene: a cut of 0.3 lies below 1/√6, so nothing is debris.
  const auto k = run_size_distribution({p.impact, p.fragments, p.sizes, p.psd, "test", 0.3, {}});
  EXPECT_DOUBLE_EQ(k["breakage_ratio"].get<double>(), 0.0);
  const auto s = run_size_distribution({p.impact, p.fragments, p.sizes, p.psd, "test", std::nullopt, {"analysis.debris_cut=0.45"}});
  EXPECT_DOUBLE_EQ(s["breakage_ratio"].get<double>(), 8.0 / 12.0);
  EXPECT_EQ(s["debris_cut"], 0.45);
}

TEST(AnalysisRuns, FilesFromDifferentImpactsAreRejected) {
  Pipeline p;
  write_impact(p.impact);
  run_label_fragments(p.impact, p.fragments, "test");
  run_fit_ellipsoid({p.impact, p.fragments, p.sizes, "test", std::nullopt, std::nullopt, {}});
  const std::string other = tmp("other.h5"), out = tmp("out.h5");
  write_impact(other, 1.5);  // same counts, one mass differs: only the digest tells
  fs::remove(out);
  try {
    run_fit_ellipsoid({other, p.fragments, out, "test", std::nullopt, std::nullopt, {}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("impact_digest"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_THROW(run_size_distribution({other, p.fragments, p.sizes, tmp("x.json"), "test", std::nullopt, {}}), InputError);
  EXPECT_FALSE(fs::exists(tmp("x.json")));
}

TEST(AnalysisRuns, BadImpactFiles) {
  const std::string path = tmp("bad.h5"), out = tmp("bad_out.h5");
  write_impact(path, std::nan(""));
  EXPECT_THROW(run_label_fragments(path, out, "test"), InputError);
  write_impact(path, 1.0, false);
  EXPECT_THROW(run_label_fragments(path, out, "test"), InputError);
  write_impact(path, 1.0, true, 12);
  try {
    run_label_fragments(path, out, "test");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/bonds/particles: bond 1: must be a particle index in [0, 12), got 12"),
              std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}
