// pomeseg-cli bench quality: both methods scored per scene on the same maps, summaries with 95 % intervals, the seed
// split named, bad seed ranges refused.
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace pomeseg::test {
namespace {

std::vector<nlohmann::json> lines(const std::string& out) {
  std::vector<nlohmann::json> result;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) {
      result.push_back(nlohmann::json::parse(line));
    }
  }
  return result;
}

TEST(CliBenchQuality, ScoresBothMethodsPerSceneAndSummarisesWithIntervals) {
  const ProcessResult r = runCli({"bench", "quality", "--presets", "trellis-demo", "--seeds", "7..8", "--views", "2",
                                  "--selection", "pattern", "--sweeps", "20", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto all = lines(r.out);
  ASSERT_EQ(all.size(), 6U) << r.out;  // 2 scenes x 2 methods, then a summary per method
  std::set<std::string> methods;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(all[i]["type"], "run");
    EXPECT_EQ(all[i]["split"], "tuning") << "seeds below 1000";
    EXPECT_EQ(all[i]["bins"].size(), 4U);
    EXPECT_GT(all[i]["apples"].get<int>(), 10);
    methods.insert(all[i]["method"].get<std::string>());
  }
  EXPECT_EQ(methods, (std::set<std::string>{"dp-gpis", "baseline"}));
  EXPECT_TRUE(all[0].contains("entropy_auroc") || all[1].contains("entropy_auroc")) << "DP-GPIS scores its entropy";
  for (std::size_t i = 4; i < 6; ++i) {
    const auto& s = all[i];
    EXPECT_EQ(s["type"], "summary");
    EXPECT_EQ(s["scenes"], 2);
    EXPECT_EQ(s["f1"]["n"], 2);
    const double mean = s["f1"]["mean"].get<double>();
    EXPECT_LE(s["f1"]["ci95"][0].get<double>(), mean);
    EXPECT_GE(s["f1"]["ci95"][1].get<double>(), mean);
    EXPECT_LE(s["f1"]["min"].get<double>(), mean);
    EXPECT_GE(s["f1"]["max"].get<double>(), mean);
    EXPECT_TRUE(s.contains("f1_10_25") && s.contains("median_center_error_mm"));
  }
  // The same scene and seed score the same way twice (the runs are seeded).
  const ProcessResult again = runCli({"bench", "quality", "--presets", "trellis-demo", "--seeds", "7", "--views", "2",
                                      "--selection", "pattern", "--sweeps", "20", "--json"});
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_EQ(lines(again.out)[0]["f1_all"], all[0]["f1_all"]);
}

TEST(CliBenchQuality, ARowRigScansWithTheChosenCameraAtItsStandoff) {
  const TempDir dir;
  writeFile(dir / "cfg.json", R"({"segmentation": {"sweeps": 30, "burn_in": 10}})");
  const ProcessResult r = runCli({"bench", "quality", "--presets", "trellis-demo", "--seeds", "5", "--views", "1",
                                  "--selection", "row", "--camera-profile", "d435", "--standoff", "1.3", "1.5",
                                  "--config", (dir / "cfg.json").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto all = lines(r.out);
  ASSERT_EQ(all.size(), 4U) << r.out;
  EXPECT_EQ(all[0]["camera_profile"], "d435");
  const double standoff = all[0]["standoff_m"].get<double>();
  EXPECT_GE(standoff, 1.3);
  EXPECT_LE(standoff, 1.5);
  EXPECT_EQ(all[1]["standoff_m"], all[0]["standoff_m"]) << "both methods score the same scan";
  EXPECT_EQ(all[2]["camera_profile"], "d435");
  EXPECT_EQ(all[2]["standoff_m"], (nlohmann::json{1.3, 1.5}));
  expectCliError({"bench", "quality", "--seeds", "5", "--camera-profile", "d435"}, {"--camera-profile", "row"});
  expectCliError({"bench", "quality", "--seeds", "5", "--selection", "row", "--camera-profile", "kinect-v9"},
                 {"--camera-profile"});
}

TEST(CliBenchQuality, BadSeedRangesAreOneLine) {
  expectCliError({"bench", "quality", "--seeds", "9..3"}, {"--seeds", "upwards"});
  expectCliError({"bench", "quality", "--seeds", "many"}, {"--seeds", "many"});
  expectCliError({"bench", "quality", "--selection", "random"}, {"--selection"});
}

}  // namespace
}  // namespace pomeseg::test
