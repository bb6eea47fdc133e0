#include "engine/session/session_reader.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::test {
namespace {

TEST(CliSimulate, WritesAValidSessionQuickly) {
  TempDir dir;
  const auto out = dir / "session";
  const ProcessResult r =
      runCli({"simulate", "--preset", "trellis-demo", "--views", "5", "--seed", "1", "--out", out.string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["views"], 5);
  EXPECT_EQ(summary["apples"], 25);
  EXPECT_GE(summary["apples_visible_25"].get<int>(), 3) << "leaves lying on apples hide some of the few seen";
  const session::SessionReader reader(out);
  ASSERT_EQ(reader.size(), 5U);
  EXPECT_EQ(reader.poses().size(), 5U);
  ASSERT_TRUE(reader.groundTruth().has_value());
  EXPECT_EQ(reader.groundTruth()->apples.size(), 25U);
  EXPECT_EQ(reader.groundTruth()->truePoses.size(), 5U);
  for (std::size_t i = 0; i < reader.size(); ++i) {
    const auto frame = reader.readFrame(i);
    EXPECT_EQ(frame.depth.width, 640);
    EXPECT_EQ(frame.depth.height, 480);
    EXPECT_TRUE(frame.labels.has_value());
  }
  for (const char* file : {"session.json", "poses.txt", "scene_gt.json", "scene.json", "color/000004.png",
                           "depth/000004.png", "labels/000004.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
}

TEST(CliSimulate, TheSameSeedGivesTheSameSession) {
  TempDir dir;
  for (const char* name : {"a", "b"}) {
    const ProcessResult r = runCli({"simulate", "--preset", "single-apple", "--views", "2", "--seed", "9", "--out",
                                    (dir / name).string(), "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  for (const char* file : {"depth/000001.png", "labels/000001.png", "color/000000.png", "poses.txt", "scene_gt.json"}) {
    EXPECT_EQ(readFile(dir / "a" / file), readFile(dir / "b" / file)) << file;
  }
}

TEST(CliSimulate, ASceneFileWorksLikeAPreset) {
  TempDir dir;
  writeFile(dir / "tiny.json", R"({"name": "tiny", "apples": {"count": 3}, "leaves": {"count": 50}})");
  const ProcessResult r = runCli(
      {"simulate", "--scene", (dir / "tiny.json").string(), "--views", "1", "--out", (dir / "s").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["apples"], 3);
}

TEST(CliSimulate, RealismIsTheDefaultAndEachEffectCanBeTurnedOff) {
  TempDir dir;
  const auto metadataOf = [&](const std::vector<std::string>& extra, const std::string& name) {
    std::vector<std::string> args{"simulate", "--preset", "single-apple",        "--views",
                                  "1",        "--out",    (dir / name).string(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = runCli(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(readFile(dir / name / "scene_gt.json"));
  };
  const auto real = metadataOf({}, "real");
  EXPECT_TRUE(real["light"]["realistic"].get<bool>());
  EXPECT_GT(real["noise"]["correlated_noise_ratio"].get<double>(), 0.0);
  EXPECT_GT(real["noise"]["focal_error"].get<double>(), 0.0);
  EXPECT_GT(real["calibration"]["joint_offset_sigma_rad"].get<double>(), 0.0);
  EXPECT_GT(real["leaves_on_apples"].get<double>(), 0.0);
  const auto some = metadataOf({"--ideal", "ripple, calibration"}, "some");
  EXPECT_EQ(some["noise"]["correlated_noise_ratio"].get<double>(), 0.0);
  EXPECT_EQ(some["calibration"]["joint_offset_sigma_rad"].get<double>(), 0.0);
  EXPECT_GT(some["noise"]["range_bias_k_per_m"].get<double>(), 0.0) << "only the named effects";
  EXPECT_TRUE(some["light"]["realistic"].get<bool>());
  const auto ideal = metadataOf({"--ideal", "all"}, "ideal");
  EXPECT_FALSE(ideal["light"]["realistic"].get<bool>());
  EXPECT_EQ(ideal["noise"]["range_bias_k_per_m"].get<double>(), 0.0);
  EXPECT_EQ(ideal["noise"]["color_shift_px"], nlohmann::json::array({0, 0}));
  EXPECT_EQ(ideal["leaves_on_apples"].get<double>(), 0.0);
  expectCliError({"simulate", "--ideal", "shadows,gravity", "--out", (dir / "x").string()},
                 {"--ideal", "unknown effect 'gravity'", "leaves-on-apples"});
}

TEST(CliSimulate, BadInput) {
  TempDir dir;
  expectCliError({"simulate", "--preset", "mars", "--out", (dir / "x").string()},
                 {"--preset", "unknown preset 'mars'"});
  expectCliError({"simulate", "--scene", (dir / "none.json").string(), "--out", (dir / "x").string()},
                 {"none.json", "no such file"});
  writeFile(dir / "bad.json", R"({"apples": {"count": "lots"}})");
  expectCliError({"simulate", "--scene", (dir / "bad.json").string(), "--out", (dir / "x").string()},
                 {"bad.json", "apples.count"});
  expectCliError({"simulate", "--views", "0", "--out", (dir / "x").string()}, {"--views"});
  expectCliError({"simulate", "--preset", "trellis-demo"}, {"--out"});
  expectCliError({"simulate", "--preset", "trellis-demo", "--scene", "a.json", "--out", "x"}, {"--scene"});
  // An existing session is not overwritten by accident.
  ASSERT_EQ(runCli({"simulate", "--preset", "single-apple", "--views", "1", "--out", (dir / "s").string(), "--quiet"})
                .exitCode,
            0);
  expectCliError({"simulate", "--preset", "single-apple", "--views", "1", "--out", (dir / "s").string(), "--quiet"},
                 {"already holds a session"});
}

}  // namespace
}  // namespace pomeseg::test
