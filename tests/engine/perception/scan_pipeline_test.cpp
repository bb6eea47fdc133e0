// The whole perception pipeline on simulated scans, real clouds and bad frames.
#include "engine/perception/scan_pipeline.h"

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/perception/run_output.h"
#include "engine/sim/realism.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"
#include "tests/engine/perception/perception_test_data.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <numbers>

namespace pomeseg::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class SimulatedScan : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulationOptions o;
    o.views = 5;
    o.seed = 2;
    o.fkError = {0.005, 0.5 * kDeg, 2};
    // Issue 4's registration targets are for the SR300 in the light it is made for (indoors) and a calibrated camera;
    // the sun and the calibration errors are measured on their own below.
    sim::SceneSpec spec = sim::loadPreset("trellis-demo", pomeseg::test::datasets());
    sim::turnOffEffects({"light", "intrinsics", "calibration"}, o, spec);
    session = std::make_unique<sim::SimulatedSession>(simrig::simulateAimedSession(spec, o));
  }
  static void TearDownTestSuite() { session.reset(); }
  static std::unique_ptr<sim::SimulatedSession> session;
};
std::unique_ptr<sim::SimulatedSession> SimulatedScan::session;

/// Share of the filtered map's points that are apple points (labels 1..25 are the demo's apples).
double appleShare(const PipelineResult& r) {
  std::size_t apple = 0;
  for (const float l : r.map.field("label")->values) {
    apple += (l >= 1.F && l <= 25.F) ? 1 : 0;
  }
  return static_cast<double>(apple) / static_cast<double>(std::max<std::size_t>(r.map.size(), 1));
}

TEST(SimulatedScanInSunlight, RegistrationStillReducesTheArmsError) {
  sim::SimulationOptions o;
  o.views = 5;
  o.seed = 2;
  o.fkError = {0.005, 0.5 * kDeg, 2};
  const auto session = simrig::simulateAimedSession(sim::loadPreset("trellis-demo", pomeseg::test::datasets()), o);
  ScanPipeline pipeline;
  for (const auto& v : session.views) {
    (void)pipeline.addView(sim::frameOf(v, session.options.intrinsics));
  }
  const PipelineResult r = pipeline.finish();
  std::printf("in sunlight: prior %.2f mm / %.3f deg, aligned %.2f mm / %.3f deg\n",
              1000 * r.summary.medianPrior.translation, r.summary.medianPrior.rotation / kDeg,
              1000 * r.summary.medianAligned.translation, r.summary.medianAligned.rotation / kDeg);
  EXPECT_EQ(r.summary.accepted, 4U);
  // Measured (seed 2): 5.9 mm / 0.68 deg before, 2.7 mm / 0.20 deg after. The intrinsics error bends every view a
  // little differently, which no rigid correction removes, so less of the translation error goes than indoors.
  EXPECT_LT(r.summary.medianAligned.translation, 0.75 * r.summary.medianPrior.translation);
  EXPECT_LT(r.summary.medianAligned.rotation, r.summary.medianPrior.rotation / 2);
  // The colour filter keeps the fruit and a few leaves (sunlit, yellowing): docs/simulator.md, "Colours".
  EXPECT_GT(appleShare(r), 0.8);
  EXPECT_LT(appleShare(r), 0.995);
  std::printf(
      "in sunlight, miscalibrated: aligned %.2f mm / %.3f deg from the true trajectory; apple share of the "
      "filtered map %.2f\n",
      1000 * r.summary.medianAligned.translation, r.summary.medianAligned.rotation / kDeg, appleShare(r));
}

TEST_F(SimulatedScan, RegistrationFixesTheArmsErrorToTheTargets) {
  ScanPipeline pipeline;
  for (const auto& v : session->views) {
    (void)pipeline.addView(sim::frameOf(v, session->options.intrinsics));
  }
  const PipelineResult r = pipeline.finish();
  EXPECT_EQ(r.summary.views, 5U);
  EXPECT_EQ(r.summary.accepted, 4U) << "every view after the first is refined";
  EXPECT_LT(r.summary.medianAligned.translation, r.summary.medianPrior.translation / 2) << "ICP halves the arm's error";
  // Relative to the true trajectory (after its best rigid alignment): issue 4's ≤ 2 mm / ≤ 0.2°.
  EXPECT_LT(r.summary.medianAligned.translation, 0.002);
  EXPECT_LT(r.summary.medianAligned.rotation, 0.2 * kDeg);
  // Absolute: anchoring to all arm poses beats any single one (5 mm).
  EXPECT_LT(r.summary.medianFinal.translation, 0.0045);
  // The map carries per-point view and ground-truth label; the filtered map carries parts.
  ASSERT_NE(r.mapFull.field("view"), nullptr);
  ASSERT_NE(r.mapFull.field("label"), nullptr);
  ASSERT_NE(r.map.field("part"), nullptr);
  EXPECT_GT(r.mapFull.size(), 50000U);
  EXPECT_LT(r.map.size(), r.mapFull.size() / 2) << "the colour filter keeps the fruit";
  EXPECT_GT(r.parts.parts.size(), 100U);
  std::set<float> views(r.mapFull.field("view")->values.begin(), r.mapFull.field("view")->values.end());
  EXPECT_EQ(views.size(), 5U);
  std::printf("indoor light: apple share of the filtered map %.2f\n", appleShare(r));
}

TEST_F(SimulatedScan, ReportAndRunFolder) {
  ScanPipeline pipeline;
  for (const auto& v : session->views) {
    (void)pipeline.addView(sim::frameOf(v, session->options.intrinsics));
  }
  const PipelineResult r = pipeline.finish();
  pomeseg::test::TempDir dir;
  writeRunFolder(dir.path(), r, {{"preset", "trellis-demo"}});
  for (const char* f : {"map.pcd", "map_full.pcd", "segmentation.json", "report.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const auto report = nlohmann::json::parse(pomeseg::test::readFile(dir / "report.json"));
  ASSERT_EQ(report["views"].size(), 5U);
  for (const auto& v : report["views"]) {
    for (const char* stage : {"back_projection", "filters", "registration", "map"}) {
      EXPECT_TRUE(v["timings_ms"].contains(stage));
    }
    EXPECT_TRUE(v["registration"].contains("decision"));
    EXPECT_TRUE(v["registration"].contains("correction"));
    EXPECT_TRUE(v.contains("error_final"));
  }
  EXPECT_EQ(report["input"]["preset"], "trellis-demo");
  EXPECT_TRUE(report["timings_ms"].contains("supervoxels"));
  const auto seg = nlohmann::json::parse(pomeseg::test::readFile(dir / "segmentation.json"));
  EXPECT_EQ(seg["parts"].size(), r.parts.parts.size());
  const io::LoadedCloud map = io::readCloud(dir / "map.pcd");
  EXPECT_EQ(map.cloud.size(), r.map.size());
  EXPECT_NE(map.cloud.field("part"), nullptr);
}

TEST_F(SimulatedScan, BadFramesAreSkippedWithAReason) {
  ScanPipeline pipeline;
  core::RgbdFrame good = sim::frameOf(session->views[0], session->options.intrinsics);
  core::RgbdFrame wrongSize = good;
  wrongSize.depth = core::ImageU16(320, 240, 1, 1000);
  core::RgbdFrame noDepth = good;
  noDepth.depth = core::ImageU16(640, 480, 1, 0);
  core::RgbdFrame badIntrinsics = good;
  badIntrinsics.intrinsics.fx = -1.0;
  core::RgbdFrame noColour = sim::frameOf(session->views[1], session->options.intrinsics);
  noColour.color = {};
  EXPECT_FALSE(pipeline.addView(wrongSize).used);
  EXPECT_NE(pipeline.views().back().skipped.find("320 x 240"), std::string::npos) << pipeline.views().back().skipped;
  EXPECT_FALSE(pipeline.addView(noDepth).used);
  EXPECT_NE(pipeline.views().back().skipped.find("no depth"), std::string::npos);
  EXPECT_FALSE(pipeline.addView(badIntrinsics).used);
  EXPECT_NE(pipeline.views().back().skipped.find("fx"), std::string::npos);
  EXPECT_TRUE(pipeline.addView(good).used);
  EXPECT_TRUE(pipeline.addView(noColour).used) << "a frame without colour still adds geometry";
  const PipelineResult r = pipeline.finish();
  EXPECT_EQ(r.summary.views, 2U);
  EXPECT_GE(r.warnings.size(), 3U);
}

TEST(ScanPipelineEmpty, NothingUsableGivesAnEmptyButValidRun) {
  ScanPipeline pipeline;
  core::RgbdFrame f;
  f.intrinsics = core::sr300Intrinsics();
  f.depth = core::ImageU16(640, 480, 1, 0);
  (void)pipeline.addView(f);
  const PipelineResult r = pipeline.finish();
  EXPECT_TRUE(r.mapFull.empty());
  EXPECT_TRUE(r.map.empty());
  EXPECT_TRUE(r.parts.parts.empty());
  EXPECT_FALSE(r.warnings.empty());
  pomeseg::test::TempDir dir;
  EXPECT_NO_THROW(writeRunFolder(dir.path(), r, {}));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
}

TEST(ScanPipelineStop, AStopRequestCancels) {
  ScanPipeline pipeline;
  std::stop_source stop;
  stop.request_stop();
  core::RgbdFrame f;
  f.intrinsics = core::sr300Intrinsics();
  f.depth = core::ImageU16(640, 480, 1, 4000);
  EXPECT_THROW((void)pipeline.addView(f, stop.get_token()), core::Cancelled);
  EXPECT_THROW((void)pipeline.finish({}, stop.get_token()), core::Cancelled);
}

TEST(ProcessCloud, SegmentsARealCloudWithAndWithoutColour) {
  const core::PointCloud scene = io::readCloud(pomeseg::test::testData("pcl-data/mOSD/test55.pcd")).cloud;
  PipelineConfig config = defaultPipelineConfig();
  config.color.enabled = false;
  config.supervoxels.voxelResolution = 0.008;
  config.supervoxels.seedResolution = 0.05;
  const PipelineResult withColour = processCloud(scene, config);
  EXPECT_LT(withColour.mapFull.size(), scene.size()) << "outliers are removed";
  EXPECT_GT(withColour.mapFull.size(), scene.size() * 8 / 10)
      << "the bulk survives (depth edges and far background go)";
  EXPECT_GT(withColour.parts.parts.size(), 30U);
  const PipelineResult colourless =
      processCloud(io::readCloud(pomeseg::test::testData("pcl-data/tutorials/pairwise/capture0001.pcd")).cloud, config);
  EXPECT_GT(colourless.parts.parts.size(), 30U);
  config.color = *colorFilterPreset("red");
  const PipelineResult apple = processCloud(io::readCloud(pomeseg::test::testData("uw-apple/apple.pcd")).cloud, config);
  EXPECT_GT(apple.map.size(), 2000U) << "the real apple passes the red filter";
}

TEST(PipelineConfigJson, RoundTripsAndNamesBadFields) {
  const PipelineConfig defaults = defaultPipelineConfig();
  const PipelineConfig again = pipelineConfigFromJson(pipelineConfigToJson(defaults), "config.json");
  EXPECT_EQ(pipelineConfigToJson(again), pipelineConfigToJson(defaults));
  PipelineConfig models = defaults;
  models.colorPreset.clear();
  models.color.models = {{{0.5F, 0.5F, 0.5F}, 0.1F}};
  const PipelineConfig modelsAgain = pipelineConfigFromJson(pipelineConfigToJson(models), "config.json");
  EXPECT_EQ(pipelineConfigToJson(modelsAgain), pipelineConfigToJson(models));
  const auto expectError = [](const char* text, const char* part) {
    try {
      (void)pipelineConfigFromJson(nlohmann::json::parse(text), "config.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("config.json"), std::string::npos);
    }
  };
  expectError(R"({"registraton": {}})", "'registraton' is not a known setting");
  expectError(R"({"registration": {"voxel": -1}})", "registration.voxel");
  expectError(R"({"registration": {"distances": []}})", "registration.distances");
  expectError(R"({"view": {"range_min": 2, "range_max": 1}})", "view.range_min");
  expectError(R"({"color_filter": {"preset": "purple"}})", "color_filter.preset");
  expectError(R"({"color_filter": {"models": [[0.1, 2, 0.5, 0.05]]}})", "color_filter.models");
  expectError(R"({"color_filter": {"models": [[0.1, 0.5, 0.5]]}})", "color_filter.models");
  expectError(R"({"color_filter": {"preset": "red", "models": [[0.1, 0.5, 0.5, 0.05]]}})", "not both");
  expectError(R"({"supervoxels": {"seed_resolution": 0.001, "voxel_resolution": 0.01}})",
              "supervoxels.seed_resolution");
  expectError(R"({"outliers": {"neighbours": 2.5}})", "outliers.neighbours");
  const PipelineConfig custom = pipelineConfigFromJson(
      nlohmann::json::parse(R"({"color_filter": {"preset": "red", "tolerance_scale": 1.5}, "map": {"voxel": 0.004}})"),
      "x");
  EXPECT_FLOAT_EQ(custom.color.toleranceScale, 1.5F);
  ASSERT_EQ(custom.color.models.size(), 1U);
  EXPECT_DOUBLE_EQ(custom.mapVoxel, 0.004);
  EXPECT_EQ(custom.colorPreset, "red");
}

}  // namespace
}  // namespace pomeseg::perception
