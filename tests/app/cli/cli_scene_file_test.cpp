// --scene FILE wherever a command takes --preset (and --scenes where it takes --presets): a scene from elsewhere runs
// like a preset; a missing or malformed file is one line.
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace pomeseg::test {
namespace {

/// Two red apples in front of the scan patch, nothing else: a scene no preset has.
std::filesystem::path twoAppleScene(const TempDir& dir) {
  const auto path = dir / "two-apples.json";
  writeFile(path, R"({"format": "pomeseg-scene", "version": 1, "name": "two-apples",
    "trellis": {"enabled": false, "plane_x": 0.9, "center_y": 0.0, "bottom_z": -0.4, "height": 1.5},
    "apples": {"count": 0}, "leaves": {"count": 0}, "background": {"ground_z": -0.92, "wall_x": 2.8},
    "extra_apples": [{"center": [0.82, -0.06, 0.35], "radius": 0.04, "color": "red"},
                     {"center": [0.82, 0.06, 0.35], "radius": 0.035, "color": "red"}]})");
  return path;
}

TEST(CliSceneFile, ScanSimulatesAndSegmentsASceneFile) {
  const TempDir dir;
  const auto scene = twoAppleScene(dir);
  const ProcessResult r =
      runCli({"scan", "--scene", scene.string(), "--views", "2", "--selection", "pattern", "--sweeps", "30", "--out",
              (dir / "run").string(), "--save-session", (dir / "session").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto truth = nlohmann::json::parse(readFile(dir / "session" / "scene_gt.json"));
  EXPECT_EQ(truth["apples"].size(), 2U) << "the file's two apples, not a preset's";
  const ProcessResult e = runCli({"evaluate", "--pred", (dir / "run" / "apples.json").string(), "--gt",
                                  (dir / "session" / "scene_gt.json").string(), "--json"});
  ASSERT_EQ(e.exitCode, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["matched"], 2);
}

TEST(CliSceneFile, EveryPresetCommandTakesAScene) {
  const TempDir dir;
  const auto scene = twoAppleScene(dir).string();
  const ProcessResult fig5 =
      runCli({"experiment", "fig5", "--scene", scene, "--views", "1", "--voxel-resolutions", "0.004",
              "--seed-resolutions", "0.02", "--sweeps", "10", "--out", (dir / "fig5").string(), "--json"});
  EXPECT_EQ(fig5.exitCode, 0) << fig5.err;
  const ProcessResult views = runCli({"bench", "views", "--scenes", scene, "--seeds", "1", "--views", "2",
                                      "--selections", "farthest", "--sweeps", "10", "--json"});
  ASSERT_EQ(views.exitCode, 0) << views.err;
  EXPECT_NE(views.out.find("\"preset\":\"two-apples\""), std::string::npos)
      << "named by the file's stem: " << views.out;
  const ProcessResult pipeline =
      runCli({"bench", "pipeline", "--scene", scene, "--sessions", "1", "--views", "2", "--no-grid", "--json"});
  EXPECT_EQ(pipeline.exitCode, 0) << pipeline.err;
}

TEST(CliSceneFile, AMissingOrBrokenSceneIsOneLine) {
  const TempDir dir;
  expectCliError({"scan", "--scene", (dir / "none.json").string(), "--out", (dir / "r").string()}, {"none.json"});
  writeFile(dir / "broken.json", R"({"format": "pomeseg-scene", "version": 1, "apples": {"count": -3}})");
  expectCliError({"scan", "--scene", (dir / "broken.json").string(), "--out", (dir / "r").string()},
                 {"broken.json", "apples"});
  expectCliError(
      {"scan", "--preset", "trellis-demo", "--scene", (dir / "broken.json").string(), "--out", (dir / "r").string()},
      {"--scene"});
  expectCliError({"scan", "--preset", "orchard", "--out", (dir / "r").string()}, {"orchard", "trellis-demo"});
}

}  // namespace
}  // namespace pomeseg::test
