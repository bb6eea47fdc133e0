// pomeseg-cli import-rgbd, scan, segment, config and bench pipeline.
#include "engine/io/cloud_reader.h"
#include "engine/io/image_io.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

namespace pomeseg::test {
namespace {

/// A real depth + colour frame recovered from an organised Kinect-class cloud, with its intrinsics.
struct FrameFiles {
  std::filesystem::path color, depth, intrinsics;
  std::size_t finitePoints = 0;
};

FrameFiles writeRealFrame(const TempDir& dir) {
  io::CloudReadOptions keep;
  keep.keepNonFinite = true;
  const core::PointCloud cloud = io::readCloud(testData("pcl-data/mOSD/test55.pcd"), keep).cloud;
  core::ImageU16 depth(640, 480, 1, 0);
  core::ImageRgb8 color(640, 480, 3, 0);
  FrameFiles files{dir / "c.png", dir / "d.png", dir / "k.json", 0};
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const auto i = static_cast<std::size_t>(v) * 640 + u;
      if (cloud.points[i].allFinite()) {
        depth.at(u, v) = static_cast<std::uint16_t>(std::lround(cloud.points[i].z() * 1000.F));
        ++files.finitePoints;
      }
      color.at(u, v, 0) = cloud.colors[i].r;
      color.at(u, v, 1) = cloud.colors[i].g;
      color.at(u, v, 2) = cloud.colors[i].b;
    }
  }
  io::writeU16Png(files.depth, depth);
  io::writeColorPng(files.color, color);
  writeFile(files.intrinsics,
            R"({"width": 640, "height": 480, "fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5, "depth_scale": 0.001})");
  return files;
}

TEST(CliImportRgbd, BackProjectsARealFrame) {
  TempDir dir;
  const FrameFiles f = writeRealFrame(dir);
  const ProcessResult r =
      runCli({"import-rgbd", "--color", f.color.string(), "--depth", f.depth.string(), "--intrinsics",
              f.intrinsics.string(), "--out", (dir / "cloud.pcd").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["points"], f.finitePoints);
  EXPECT_EQ(summary["frame"], "camera");
  const io::LoadedCloud cloud = io::readCloud(dir / "cloud.pcd");
  EXPECT_EQ(cloud.cloud.size(), f.finitePoints);
  EXPECT_TRUE(cloud.cloud.hasColors());
  EXPECT_GT(cloud.cloud.bounds().min.z(), 0.4F);
}

TEST(CliImportRgbd, PoseMovesTheCloudAndFloatDepthWorks) {
  TempDir dir;
  const FrameFiles f = writeRealFrame(dir);
  core::ImageF32 metres(640, 480, 1, std::nanf(""));
  const core::ImageU16 mm = io::readU16Image(f.depth);
  for (std::size_t i = 0; i < mm.data.size(); ++i) {
    if (mm.data[i] != 0) {
      metres.data[i] = static_cast<float>(mm.data[i]) * 0.001F;
    }
  }
  io::writeF32Tiff(dir / "d.tiff", metres);
  const ProcessResult r =
      runCli({"import-rgbd", "--depth", (dir / "d.tiff").string(), "--intrinsics", f.intrinsics.string(), "--pose",
              "1 2 3 0 0 0 1", "--out", (dir / "moved.ply").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frame"], "base");
  const io::LoadedCloud cloud = io::readCloud(dir / "moved.ply");
  EXPECT_EQ(cloud.cloud.size(), f.finitePoints);
  EXPECT_FALSE(cloud.cloud.hasColors());
  EXPECT_GT(cloud.cloud.bounds().min.z(), 3.4F);
}

TEST(CliImportRgbd, BadInput) {
  TempDir dir;
  const FrameFiles f = writeRealFrame(dir);
  const auto args = [&](const std::string& intrinsics, const std::string& depth, const std::string& color) {
    std::vector<std::string> a = {"import-rgbd",           "--depth", depth, "--intrinsics", intrinsics, "--out",
                                  (dir / "x.pcd").string()};
    if (!color.empty()) {
      a.insert(a.end(), {"--color", color});
    }
    return a;
  };
  writeFile(dir / "zero.json",
            R"({"width": 640, "height": 480, "fx": 0, "fy": 525, "cx": 319.5, "cy": 239.5, "depth_scale": 0.001})");
  expectCliError(args((dir / "zero.json").string(), f.depth.string(), ""),
                 {"zero.json", "fx must be a positive number"});
  writeFile(dir / "neg.json",
            R"({"width": -640, "height": 480, "fx": 1, "fy": 525, "cx": 319.5, "cy": 239.5, "depth_scale": 0.001})");
  expectCliError(args((dir / "neg.json").string(), f.depth.string(), ""), {"neg.json", "width"});
  writeFile(dir / "small.json",
            R"({"width": 320, "height": 240, "fx": 262, "fy": 262, "cx": 160, "cy": 120, "depth_scale": 0.001})");
  expectCliError(args((dir / "small.json").string(), f.depth.string(), ""), {"d.png", "640 x 480"});
  expectCliError(args(f.intrinsics.string(), (dir / "none.png").string(), ""), {"none.png", "no such file"});
  expectCliError(args(f.intrinsics.string(), f.color.string(), ""), {"c.png", "16-bit"});
  expectCliError(args(f.intrinsics.string(), f.depth.string(), (dir / "nocolour.png").string()),
                 {"nocolour.png", "no such file"});
  expectCliError({"import-rgbd", "--depth", f.depth.string(), "--intrinsics", f.intrinsics.string(), "--pose", "1 2",
                  "--out", "x.pcd"},
                 {"--pose"});
  // All-zero depth: a warning and an empty but valid cloud.
  io::writeU16Png(dir / "zeros.png", core::ImageU16(640, 480, 1, 0));
  const ProcessResult r = runCli(args(f.intrinsics.string(), (dir / "zeros.png").string(), ""));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("no pixel has a valid depth"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "x.pcd"));
}

TEST(CliScan, SimulatedPresetToARunFolder) {
  TempDir dir;
  const ProcessResult r = runCli({"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "2", "--out",
                                  (dir / "run").string(), "--save-session", (dir / "session").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["views_used"], 3);
  // Views after the first are refined, or keep the arm's pose with the reason (realistic dropouts and calibration
  // errors can leave a 3-view scan too little overlap: 2 of seeds 1-5 keep one pose).
  EXPECT_GE(summary["registration_accepted"].get<int>(), 1);
  if (summary["registration_accepted"].get<int>() < 2) {
    ASSERT_TRUE(summary.contains("warnings")) << r.out;
    EXPECT_NE(summary["warnings"].dump().find("kept the arm's pose"), std::string::npos) << r.out;
  }
  EXPECT_GT(summary["parts"].get<int>(), 50);
  for (const char* f : {"map.pcd", "map_full.pcd", "segmentation.json", "report.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / f)) << f;
  }
  // Every executed move was checked against the true scene: none touched a post, wire, the floor or the wall.
  const auto scanReport = nlohmann::json::parse(readFile(dir / "run" / "report.json"));
  const auto& contacts = scanReport["input"]["contacts"];
  ASSERT_TRUE(contacts.is_object()) << scanReport["input"];
  EXPECT_EQ(contacts["moves_checked"], 3) << "a move to each of the three views";
  EXPECT_EQ(contacts["fixed_obstacles"], 0) << contacts["descriptions"];
  // The saved session replays through scan --session to the same map.
  const ProcessResult again =
      runCli({"scan", "--session", (dir / "session").string(), "--out", (dir / "run2").string(), "--json"});
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["map_points"], summary["map_points"]);
  const auto report = nlohmann::json::parse(readFile(dir / "run2" / "report.json"));
  EXPECT_EQ(report["input"]["frames"], 3);
  EXPECT_EQ(report["views"].size(), 3U);
}

TEST(CliScan, BadInput) {
  TempDir dir;
  expectCliError({"scan", "--session", (dir / "none").string(), "--out", (dir / "run").string()},
                 {"none", "no such folder"});
  writeFile(dir / "bad.json", R"({"registration": {"voxl": 0.01}})");
  expectCliError({"scan", "--preset", "single-apple", "--views", "1", "--config", (dir / "bad.json").string(), "--out",
                  (dir / "run").string()},
                 {"bad.json", "registration.voxl"});
  expectCliError({"scan", "--out", (dir / "run").string(), "--preset", "nope"}, {"unknown preset 'nope'"});
  // Combinations that used to be ignored or undefined: a ROS camera with recorded frames or the simulated pattern,
  // the in-process pattern with a remote arm.
  expectCliError({"scan", "--session", (dir / "none").string(), "--camera", "ros", "--out", (dir / "run").string()},
                 {"--camera ros", "--session"});
  expectCliError({"scan", "--selection", "pattern", "--camera", "ros", "--out", (dir / "run").string()},
                 {"--camera ros", "pattern"});
  expectCliError({"scan", "--selection", "pattern", "--armd", "127.0.0.1:9", "--out", (dir / "run").string()},
                 {"--selection pattern", "--armd"});
  // A recorded session has no scene_gt.json, and evaluate says so.
  std::filesystem::create_directories(dir / "recorded");
  writeFile(dir / "recorded" / "session.json", "{}");
  writeFile(dir / "apples.json", R"({"apples": []})");
  expectCliError(
      {"evaluate", "--pred", (dir / "apples.json").string(), "--gt", (dir / "recorded" / "scene_gt.json").string()},
      {"no ground truth", "--gt-labels"});
}

TEST(CliSegment, OneRealCloud) {
  TempDir dir;
  const ProcessResult r = runCli(
      {"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--out", (dir / "run").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_GT(summary["filtered_points"].get<int>(), 1500) << "the red apple passes the colour filter";
  EXPECT_GT(summary["parts"].get<int>(), 5);
  // A cloud without colour: nothing for the colour filter to judge, everything is kept (a whole
  // room: ~15k parts, so only a few sweeps here).
  const ProcessResult grey =
      runCli({"segment", "--cloud", testData("pcl-data/tutorials/pairwise/capture0001.pcd").string(), "--out",
              (dir / "grey").string(), "--sweeps", "6", "--chains", "1", "--json"});
  ASSERT_EQ(grey.exitCode, 0) << grey.err;
  const auto g = nlohmann::json::parse(grey.out);
  EXPECT_EQ(g["filtered_points"], g["map_points"]);
  expectCliError({"segment", "--cloud", (dir / "none.pcd").string(), "--out", (dir / "x").string()},
                 {"none.pcd", "no such file"});
}

TEST(CliSegment, ACameraProfileSetsTheDefaultsAndTheReportStatesThem) {
  TempDir dir;
  // The real apple is about 0.74 m from the camera: the D435's defaults follow that range.
  ProcessResult r = runCli({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--camera-profile", "d435",
                            "--out", (dir / "run").string(), "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto report = nlohmann::json::parse(readFile(dir / "run" / "report.json"));
  const auto& camera = report["input"]["camera_defaults"];
  EXPECT_EQ(camera["profile"], "d435");
  EXPECT_NEAR(camera["working_distance_m"].get<double>(), 0.74, 0.05) << "the cloud's median range";
  EXPECT_EQ(camera["working_distance_from"], "configuration");
  EXPECT_GT(camera["derived"]["gpis_noise_sigma"].get<double>(), 0.0);
  // An explicit config value wins over the profile's.
  writeFile(dir / "voxel.json", R"({"map": {"voxel": 0.005}})");
  r = runCli({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--camera-profile", "azure-kinect-nfov",
              "--working-distance", "1.2", "--config", (dir / "voxel.json").string(), "--out", (dir / "run2").string(),
              "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto second = nlohmann::json::parse(readFile(dir / "run2" / "report.json"));
  EXPECT_EQ(second["input"]["camera_defaults"]["working_distance_m"], 1.2);
  expectCliError({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--camera-profile", "kinect-v9",
                  "--out", (dir / "x").string()},
                 {"kinect-v9"});
  expectCliError({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--camera-profile", "sr300",
                  "--working-distance", "4", "--out", (dir / "x").string()},
                 {"outside", "sr300"});
}

TEST(CliConfig, PrintsAConfigThatScanAccepts) {
  TempDir dir;
  const ProcessResult printed = runCli({"config"});
  ASSERT_EQ(printed.exitCode, 0);
  writeFile(dir / "config.json", printed.out);
  const ProcessResult r = runCli({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--config",
                                  (dir / "config.json").string(), "--out", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(CliBench, PipelineJsonLines) {
  const ProcessResult r = runCli({"bench", "pipeline", "--sessions", "1", "--views", "3", "--no-grid", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream lines(r.out);
  std::set<std::string> types;
  for (std::string line; std::getline(lines, line);) {
    types.insert(nlohmann::json::parse(line)["type"].get<std::string>());
  }
  for (const char* t : {"session", "registration", "timing", "real_registration"}) {
    EXPECT_EQ(types.count(t), 1U) << t;
  }
}

}  // namespace
}  // namespace pomeseg::test
