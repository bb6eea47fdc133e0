#include "engine/sim/scene_spec.h"

#include "engine/core/error.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::sim {
namespace {

void expectSpecError(const std::string& json, const std::string& part) {
  try {
    (void)parseSceneSpec(json, "scene.json");
    ADD_FAILURE() << "accepted: " << json;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.json"), std::string::npos) << what;
    EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
  }
}

TEST(SceneSpec, PresetsLoad) {
  for (const auto& name : presetNames()) {
    const SceneSpec spec = loadPreset(name, test::datasets());
    EXPECT_EQ(spec.name, name);
  }
  const SceneSpec demo = loadPreset("trellis-demo", test::datasets());
  EXPECT_EQ(demo.appleCount, 25);
  EXPECT_DOUBLE_EQ(demo.width, 1.5);
  EXPECT_DOUBLE_EQ(demo.height, 1.5);
  const SceneSpec dense = loadPreset("trellis-dense", test::datasets());
  EXPECT_GT(dense.appleCount, demo.appleCount);
  EXPECT_GT(dense.clusterProbability, demo.clusterProbability);
  const SceneSpec single = loadPreset("single-apple", test::datasets());
  EXPECT_FALSE(single.trellis);
  ASSERT_EQ(single.extraApples.size(), 1U);
  EXPECT_DOUBLE_EQ(single.extraApples[0].radius, 0.04);
}

TEST(SceneSpec, UnknownPresetIsAClearError) {
  try {
    (void)loadPreset("orchard-on-mars", test::datasets());
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown preset 'orchard-on-mars'"), std::string::npos);
  }
}

TEST(SceneSpec, RoundTripsThroughJson) {
  SceneSpec spec = loadPreset("trellis-dense", test::datasets());
  spec.extraApples.push_back({Eigen::Vector3d(0.8, 0.1, 0.2), 0.041, "green"});
  const SceneSpec again = parseSceneSpec(sceneSpecToJson(spec), "round trip");
  EXPECT_EQ(again.name, spec.name);
  EXPECT_EQ(again.appleCount, spec.appleCount);
  EXPECT_EQ(again.leafCount, spec.leafCount);
  EXPECT_DOUBLE_EQ(again.clusterProbability, spec.clusterProbability);
  EXPECT_EQ(again.clusterMax, spec.clusterMax);
  ASSERT_EQ(again.extraApples.size(), 1U);
  EXPECT_EQ(again.extraApples[0].color, "green");
  EXPECT_APPROX(again.extraApples[0].centre, spec.extraApples[0].centre);
}

TEST(SceneSpec, DefaultsFillMissingFields) {
  const SceneSpec spec = parseSceneSpec(R"({"apples": {"count": 3}})", "x");
  EXPECT_EQ(spec.appleCount, 3);
  EXPECT_EQ(spec.leafCount, SceneSpec{}.leafCount);
}

TEST(SceneSpec, BadInputNamesTheField) {
  expectSpecError("{not json", "not valid JSON");
  expectSpecError(R"({"apples": {"count": 1e999}})", "not valid JSON");  // a number JSON cannot hold
  expectSpecError("[1, 2]", "must be a JSON object");
  expectSpecError(R"({"format": "ply"})", "'format'");
  expectSpecError(R"({"version": 7})", "'version'");
  expectSpecError(R"({"aples": {}})", "'aples': unknown field");
  expectSpecError(R"({"apples": {"count": -1}})", "apples.count");
  expectSpecError(R"({"apples": {"count": 2.5}})", "apples.count");
  expectSpecError(R"({"apples": {"radius": [0.05, 0.03]}})", "apples.radius");
  expectSpecError(R"({"apples": {"colors": {"purple": 1}}})", "apples.colors.purple");
  expectSpecError(R"({"apples": {"colors": {"red": 0}}})", "at least one share");
  expectSpecError(R"({"leaves": {"count": "many"}})", "leaves.count");
  expectSpecError(R"({"trellis": {"width": 1e9}})", "trellis.width");
  expectSpecError(R"({"trellis": {"wires": 3.5}})", "trellis.wires");
  expectSpecError(R"({"extra_apples": [{"center": [1, 2]}]})", "extra_apples[0].center");
  expectSpecError(R"({"extra_apples": [{"center": [1, 2, 3], "color": "blue"}]})", "extra_apples[0].color");
}

TEST(SceneSpec, MissingAndHugeFiles) {
  test::TempDir dir;
  EXPECT_THROW((void)readSceneSpec(dir / "none.json"), core::InputError);
  test::writeFile(dir / "huge.json", std::string(9U << 20U, ' '));
  try {
    (void)readSceneSpec(dir / "huge.json");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("8 MiB"), std::string::npos);
  }
}

}  // namespace
}  // namespace pomeseg::sim
