#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "io/json_io.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;
using nlohmann::json;

namespace {
const std::string& scenes = test::scenes_dir;
json paper() { return read_json(scenes + "paper.json"); }
const auto error_of = test::scene_error;
}  // namespace

TEST(Scene, PaperValuesAreTheTables) {
  const Scene s = load_scene(scenes + "paper.json");
  EXPECT_EQ(s.name, "paper");
  EXPECT_DOUBLE_EQ(s.assembly.radius, 0.05);
  EXPECT_DOUBLE_EQ(s.assembly.particle_radius_min, 1.15e-3);
  EXPECT_DOUBLE_EQ(s.assembly.particle_radius_max, 1.71e-3);
  EXPECT_DOUBLE_EQ(s.bond.youngs_modulus, 28e9);
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, 60e6);
  EXPECT_DOUBLE_EQ(s.bond.shear_form_factor, 10.0 / 9.0);
  EXPECT_DOUBLE_EQ(s.particle_plate.restitution, 0.7);
  EXPECT_TRUE(s.plate.has_value());
  EXPECT_EQ(s.impact.velocities.size(), 5u);
  EXPECT_EQ(s.sha256.size(), 64u);
  EXPECT_EQ(s.resolved["bond"]["shear_form_factor"].get<double>(), 10.0 / 9.0);  // default filled in
}

TEST(Scene, TensileStressConvention) {
  EXPECT_EQ(load_scene(scenes + "paper.json").bond.tension_bending(), 1.0);  // default: Eq. 11
  json j = paper();
  for (const auto& [name, c] : {std::pair{"eq11", 1.0}, {"minus_bending", -1.0}, {"half_bending", 0.5}}) {
    j["bond"]["tensile_stress"] = name;
    const Scene s = parse_scene(j, "s.json");
    EXPECT_EQ(s.bond.tensile_stress, name);
    EXPECT_EQ(s.bond.tension_bending(), c) << name;
  }
  j["bond"]["tensile_stress"] = "taichi";
  EXPECT_NE(error_of(j).find("s.json: bond.tensile_stress: "), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(j).find("taichi"), std::string::npos) << error_of(j);
}

TEST(Scene, AllShippedScenesParse) {
  for (const char* name : {"paper", "paper-80mm", "demo", "tiny"}) EXPECT_NO_THROW(load_scene(scenes + name + ".json")) << name;
}

TEST(Scene, ErrorsNameTheKeyPathAndValue) {
  json j = paper();
  j["bond"]["tensile_strength"] = -6e7;
  EXPECT_EQ(error_of(j), "s.json: bond.tensile_strength: must be > 0, got -6e+07");
  j = paper();
  j["bond"]["colour"] = "red";
  EXPECT_EQ(error_of(j), "s.json: bond.colour: unknown key");
  j = paper();
  j["particle"].erase("density");
  EXPECT_EQ(error_of(j), "s.json: particle.density: missing");
  j = paper();
  j["assembly"]["radius"] = "big";
  EXPECT_EQ(error_of(j), "s.json: assembly.radius: must be a number, got a string \"big\"");
  j = paper();
  j["assembly"]["solid_fraction"] = 0.9;
  EXPECT_EQ(error_of(j), "s.json: assembly.solid_fraction: must be in (0, 0.7405], got 0.9");
  j = paper();
  j["assembly"]["particle_radius_min"] = 2e-3;
  EXPECT_NE(error_of(j).find("assembly.particle_radius_max: must be >= particle_radius_min"), std::string::npos);
  j = paper();
  j["assembly"]["radius"] = 1e-3;
  EXPECT_NE(error_of(j).find("assembly.radius: the assembly must hold at least one particle"), std::string::npos);
  j = paper();
  j["impact"]["angles_deg"][2] = 95;
  EXPECT_EQ(error_of(j), "s.json: impact.angles_deg[2]: must be in (0, 90], got 95");
}

TEST(Scene, OverridesAreValidatedLikeTheFile) {
  const Scene s = load_scene(scenes + "paper.json", {"numerics.time_step_factor=0.1", "analysis.ellipsoid_method=surface"});
  EXPECT_DOUBLE_EQ(s.numerics.time_step_factor, 0.1);
  EXPECT_EQ(s.analysis.ellipsoid_method, "surface");
  EXPECT_EQ(s.overrides.size(), 2u);
  EXPECT_THROW(load_scene(scenes + "paper.json", {"numerics.time_step_factor=-1"}), InputError);
  EXPECT_THROW(load_scene(scenes + "paper.json", {"numerics.no_such_key=1"}), InputError);
  EXPECT_THROW(load_scene(scenes + "paper.json", {"novalue"}), InputError);
  const Scene noplate = load_scene(scenes + "paper.json", {"plate=null"});
  EXPECT_FALSE(noplate.plate.has_value());
}

TEST(Scene, MissingAndMalformedFiles) {
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), InputError);
  try {
    load_scene(std::string(DEMBREAK_SOURCE_DIR) + "/CMakeLists.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
}

TEST(Scene, AnalysisDefaultsWhenAbsent) {
  const auto a = parse_analysis(json::object(), "x");
  EXPECT_DOUBLE_EQ(a.alpha, 0.9);
  EXPECT_DOUBLE_EQ(a.debris_cut, 0.1);
  const auto m = parse_master_curve(json{{"master_curve", {{"size", 0.02}}}}, "x");
  EXPECT_DOUBLE_EQ(m.size, 0.02);
  EXPECT_EQ(m.impact_number, 1);
}
