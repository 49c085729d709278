// The scene's cylinder and loading keys (docs/scene.md): values, defaults and the rules that tie
// them together (a loading block needs a cylinder and a platen material and has no impact sweep).
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "io/json_io.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;
using nlohmann::json;

namespace {
const std::string& scenes = test::scenes_dir;
const auto error_of = test::scene_error;
}  // namespace

TEST(SceneLoading, UcsAndBtsAreThePapersCylinder) {
  for (const char* name : {"ucs", "bts"}) {
    const Scene s = load_scene(scenes + name + ".json");
    EXPECT_EQ(s.assembly.shape, "cylinder");
    EXPECT_DOUBLE_EQ(s.assembly.diameter, 0.1);  // Appendix A: D = 100 mm
    EXPECT_DOUBLE_EQ(s.assembly.height, 0.2);    // t = 200 mm
    EXPECT_DOUBLE_EQ(s.assembly.solid_fraction, 0.63);
    ASSERT_TRUE(s.loading.has_value());
    EXPECT_EQ(s.loading->type, std::string(name) == "ucs" ? "uniaxial" : "brazilian");
    EXPECT_DOUBLE_EQ(s.loading->stop_force_fraction, 0.5);
    EXPECT_TRUE(s.impact.velocities.empty());
    EXPECT_TRUE(std::isinf(s.numerics.end_time));
    EXPECT_FALSE(s.resolved["numerics"].contains("end_time"));
    EXPECT_DOUBLE_EQ(s.plate->youngs_modulus, 200e9);  // the platens: the paper's steel plate
  }
}

TEST(SceneLoading, DefaultsAndOptionalEndTime) {
  json j = read_json(scenes + "ucs-tiny.json");
  j["loading"].erase("stop_force_fraction");
  j["numerics"]["end_time"] = 1e-3;
  const Scene s = parse_scene(j, "s.json");
  EXPECT_DOUBLE_EQ(s.loading->stop_force_fraction, 0.5);
  EXPECT_DOUBLE_EQ(s.resolved["loading"]["stop_force_fraction"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s.numerics.end_time, 1e-3);
}

TEST(SceneLoading, ImpactScenesAreUnchanged) {
  const Scene s = load_scene(scenes + "paper.json");
  EXPECT_FALSE(s.loading.has_value());
  EXPECT_EQ(s.assembly.shape, "sphere");
  EXPECT_FALSE(s.resolved.contains("loading"));
  EXPECT_FALSE(s.resolved["assembly"].contains("diameter"));
  // A sphere scene still needs its impact block and end time.
  json j = read_json(scenes + "paper.json");
  j.erase("impact");
  EXPECT_EQ(error_of(j), "s.json: impact: missing");
  j = read_json(scenes + "paper.json");
  j["numerics"].erase("end_time");
  EXPECT_EQ(error_of(j), "s.json: numerics.end_time: missing");
}

TEST(SceneLoading, RulesBetweenBlocks) {
  json j = read_json(scenes + "ucs-tiny.json");
  j["assembly"]["shape"] = "sphere";
  j["assembly"].erase("diameter");
  j["assembly"].erase("height");
  j["assembly"]["radius"] = 0.01;
  EXPECT_EQ(error_of(j), "s.json: loading.type: a \"uniaxial\" test needs assembly.shape \"cylinder\", got \"sphere\"");
  j = read_json(scenes + "ucs-tiny.json");
  j["assembly"].erase("height");
  EXPECT_EQ(error_of(j), "s.json: assembly.height: missing");
  j = read_json(scenes + "ucs-tiny.json");
  j["loading"]["ramp_time"] = -1e-6;
  EXPECT_EQ(error_of(j), "s.json: loading.ramp_time: must be >= 0, got -1e-06");
  j = read_json(scenes + "ucs-tiny.json");
  j["loading"]["max_strain"] = 0;
  EXPECT_EQ(error_of(j), "s.json: loading.max_strain: must be in (0, 1), got 0");
  j = read_json(scenes + "ucs-tiny.json");
  j["loading"]["colour"] = 1;
  EXPECT_EQ(error_of(j), "s.json: loading.colour: unknown key");
  // A cylinder may take part in an impact (nothing in the reader forbids it).
  j = read_json(scenes + "ucs-tiny.json");
  j.erase("loading");
  j["impact"] = read_json(scenes + "tiny.json")["impact"];
  j["numerics"]["end_time"] = 1e-4;
  EXPECT_EQ(error_of(j), "");
}
