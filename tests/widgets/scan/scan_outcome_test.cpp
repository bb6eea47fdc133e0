// The scan side's pure parts, without a window: the run configuration the Scan dock makes (the same rule as
// pomeseg-cli's overrides) and the outcome a finished scan shows.
#include "widgets/scan/scan_outcome.h"

#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/robot/sawyer.h"
#include "engine/scan/run_config.h"
#include "widgets/scan/scan_overlays.h"
#include "widgets/scan/scan_settings.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace pomeseg::widgets {
namespace {

TEST(RunConfigOf, TheDocksCameraProfileSetsTheDefaultsUnlessTheDocumentNamesACamera) {
  ScanSettings settings;
  settings.cameraProfile = QStringLiteral("azure-kinect-nfov");
  const scan::RunConfig fromDock = runConfigOf(settings);
  EXPECT_EQ(fromDock.camera.profile, "azure-kinect-nfov");
  EXPECT_EQ(fromDock.pipeline.rangeMin, 0.5) << "the NFOV mode's near limit";
  settings.pipelineJson = QStringLiteral(R"({"camera": {"profile": "d435", "working_distance": 1.4}})");
  EXPECT_EQ(runConfigOf(settings).camera.profile, "d435") << "the document's camera wins";
  settings.pipelineJson = QStringLiteral(R"({"map": {"voxel": 0.006}})");
  const scan::RunConfig both = runConfigOf(settings);
  EXPECT_EQ(both.camera.profile, "azure-kinect-nfov");
  EXPECT_EQ(both.pipeline.mapVoxel, 0.006) << "explicit values win over the profile's";
}

TEST(RunConfigOf, TheDockOverridesTheDocumentAsTheCommandLineDoes) {
  ScanSettings settings;
  settings.sweeps = 30;
  settings.chains = 3;
  settings.alpha = 1.25;
  settings.minPartsPerObject = 4;
  settings.seed = 9;
  const scan::RunConfig config = runConfigOf(settings);
  EXPECT_EQ(config.segmentation.sampler.sweeps, 30);
  EXPECT_EQ(config.segmentation.sampler.burnIn, 10) << "burn-in: min(the document's 40, sweeps / 3)";
  EXPECT_EQ(config.segmentation.sampler.chains, 3);
  EXPECT_DOUBLE_EQ(config.segmentation.sampler.concentration, 1.25);
  EXPECT_EQ(config.segmentation.minPartsPerObject, 4);
  EXPECT_EQ(config.segmentation.sampler.seed, 9U);

  // The CLI's path through the same rule gives the same document.
  scan::RunConfig cli;
  scan::applyOverrides(
      cli,
      {.method = std::nullopt, .sweeps = 30, .chains = 3, .concentration = 1.25, .minPartsPerObject = 4, .seed = 9});
  EXPECT_EQ(scan::runConfigToJson(cli), scan::runConfigToJson(config));
}

TEST(RunConfigOf, APipelineDocumentIsReadAndItsSamplerStillOverridden) {
  nlohmann::json document = scan::runConfigToJson();
  document["segmentation"]["burn_in"] = 5;
  document["supervoxels"]["seed_resolution"] = 0.03;
  ScanSettings settings;
  settings.pipelineJson = QString::fromStdString(document.dump());
  settings.sweeps = 300;
  const scan::RunConfig config = runConfigOf(settings);
  EXPECT_DOUBLE_EQ(config.pipeline.supervoxels.seedResolution, 0.03);
  EXPECT_EQ(config.segmentation.sampler.burnIn, 5) << "the document's burn-in is below sweeps / 3";
  EXPECT_EQ(config.segmentation.sampler.sweeps, 300);
}

TEST(RunConfigOf, BadDocumentsAndValuesNameTheField) {
  ScanSettings settings;
  settings.pipelineJson = QStringLiteral("{\"supervoxels\": {\"seed_resolution\": -1}}");
  try {
    (void)runConfigOf(settings);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seed_resolution"), std::string::npos) << e.what();
  }
  settings.pipelineJson = QStringLiteral("{\"supervoxels\": ");
  EXPECT_THROW((void)runConfigOf(settings), core::InputError);
  settings.pipelineJson.clear();
  settings.sweeps = 0;
  EXPECT_THROW((void)runConfigOf(settings), core::InputError);
}

/// A map of 8 points in 3 parts (and one point in none): parts 0 and 1 are apple 7, part 2 background.
struct FakeScan {
  perception::PipelineResult map;
  segmentation::SegmentationResult segmentation;
  FakeScan() {
    for (int i = 0; i < 8; ++i) {
      map.map.points.emplace_back(0.01F * i, 0.F, 0.F);
      map.map.colors.push_back({200, 10, 10});
    }
    map.map.width = 8;
    map.parts.parts.resize(3);
    map.parts.pointPart = {0, 0, 1, 1, 2, 2, 2, -1};
    segmentation.posterior.object = {0, 0, -1};
    segmentation.posterior.entropy = {0.1, 0.437, 0.0};
    segmentation::AppleEstimate apple;
    apple.id = 7;
    apple.partIds = {0, 1};
    segmentation.apples = {apple};
    segmentation::SurfaceMesh surface;
    surface.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    surface.stddev = {0.0F, 0.01F, 0.04F};
    surface.faces = {{0, 1, 2}};
    segmentation.surfaces = {surface};
    segmentation.warnings = {"sampler warning"};
  }
};

TEST(MakeScanOutcome, ColoursTheMapByObjectAndEntropyAndLabelsEveryPoint) {
  const FakeScan scan;
  const std::vector<core::Pose> cameras(2, core::Pose::Identity());
  const ScanOutcome outcome = makeScanOutcome(scan.map, scan.segmentation, cameras, {"scan warning"}, 12.5);
  ASSERT_EQ(outcome.map->size(), 8U);
  ASSERT_EQ(outcome.objects->size(), 8U);
  EXPECT_EQ(outcome.objects->colors[0], core::categoricalColor(0));
  EXPECT_EQ(outcome.objects->colors[4], core::categoricalColor(-1)) << "background part: grey";
  EXPECT_EQ(outcome.objects->colors[7], (core::Rgb8{70, 70, 70})) << "no part: dark grey";

  EXPECT_DOUBLE_EQ(outcome.entropyMax, 0.44) << "the largest entropy, rounded up to 0.01 bit";
  EXPECT_EQ(outcome.entropy->colors[2], core::viridis(0.437 / 0.44));
  EXPECT_EQ(outcome.entropy->colors[4], core::viridis(0.0));

  const core::ClassTable table = core::ClassTable::standard();
  ASSERT_EQ(outcome.preLabels.size(), 8U);
  EXPECT_EQ(outcome.preLabels.classes[0], table.find("apple")->id);
  EXPECT_EQ(outcome.preLabels.instances[2], 8) << "instance = apple id + 1";
  EXPECT_EQ(outcome.preLabels.classes[5], table.find("background")->id);
  EXPECT_EQ(outcome.preLabels.classes[7], 0) << "unlabelled";
  EXPECT_FLOAT_EQ(outcome.preLabels.entropy[3], 0.437F);
  EXPECT_EQ(outcome.pointPart, scan.map.parts.pointPart);

  ASSERT_EQ(outcome.overlay.meshes.size(), 1U);
  EXPECT_EQ(outcome.overlay.meshes[0].colors[2], core::magma(0.04 / outcome.surfaceStdMax));
  EXPECT_FALSE(outcome.overlay.lines.empty()) << "the two cameras' frustums";
  ASSERT_EQ(outcome.warnings.size(), 2);
  EXPECT_EQ(outcome.warnings[0], QStringLiteral("scan warning"));
  EXPECT_EQ(outcome.warnings[1], QStringLiteral("sampler warning"));
  EXPECT_DOUBLE_EQ(outcome.seconds, 12.5);
}

TEST(MakeScanOutcome, TheFilteredOutPointsAreTheContextAndEachAppleHasItsIdAsALabel) {
  FakeScan scan;
  scan.segmentation.apples[0].centre = {0.8, 0.1, 0.3};
  scan.segmentation.apples[0].radius = 0.04;
  // Before the colour filter: the 8 map points, 3 more the filter removed, and a NaN.
  scan.map.mapFull = scan.map.map;
  for (const float y : {0.1F, 0.2F, 0.3F}) {
    scan.map.mapFull.points.emplace_back(0.F, y, 0.F);
    scan.map.mapFull.colors.push_back({20, 120, 20});
  }
  scan.map.mapFull.points.emplace_back(std::nanf(""), 0.F, 0.F);
  scan.map.mapFull.colors.push_back({0, 0, 0});
  const ScanOutcome outcome = makeScanOutcome(scan.map, scan.segmentation, {}, {}, 0.0);
  ASSERT_NE(outcome.context, nullptr);
  ASSERT_EQ(outcome.context->size(), 3U);
  EXPECT_FLOAT_EQ(outcome.context->points[2].y(), 0.3F);
  EXPECT_TRUE(outcome.context->valid());

  ASSERT_EQ(outcome.overlay.labels.size(), 1U);
  const SceneOverlay::Label& label = outcome.overlay.labels[0];
  EXPECT_EQ(label.text, "#7");
  EXPECT_EQ(label.color, core::categoricalColor(7)) << "its colour in the Objects colouring";
  EXPECT_NEAR(label.position.z(), 0.3 + 0.04, 0.01) << "just above the apple";
  EXPECT_NEAR(label.position.x(), 0.8, 1e-6);

  scan.map.mapFull = {};
  EXPECT_EQ(makeScanOutcome(scan.map, scan.segmentation, {}, {}, 0.0).context, nullptr) << "no full map: none";
}

TEST(ArmLinks, TheArmIsDrawnAsItsCentreLineAndItsCollisionVolumes) {
  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  const SceneOverlay arm = armLinks(neutral);
  EXPECT_EQ(arm.thickLines.size(), 8U);
  ASSERT_EQ(arm.solids.size(), 1U);
  const robot::SawyerModel model;
  std::size_t shapes = 0;
  for (const auto& shape : model.collisionShapes()) {
    shapes += shape.link != "base" && shape.kind != robot::CollisionShape::Kind::Box ? 1 : 0;
  }
  EXPECT_EQ(arm.solids[0].vertices.size(), shapes * 10 * 10) << "10 rings of 10 vertices per capsule";
  // Every joint of the centre line lies inside the volumes (within some capsule's radius of one of its vertices' ring).
  for (const auto& line : arm.thickLines) {
    double nearest = 1e9;
    for (const auto& v : arm.solids[0].vertices) {
      nearest = std::min(nearest, static_cast<double>((v - line.b).norm()));
    }
    EXPECT_LT(nearest, 0.12) << "a joint far from every volume";
  }
}

TEST(MakeScanOutcome, AnEmptySegmentationStillGivesAMapAndAScale) {
  FakeScan scan;
  scan.segmentation = {};
  const ScanOutcome outcome = makeScanOutcome(scan.map, scan.segmentation, {}, {}, 0.0);
  EXPECT_DOUBLE_EQ(outcome.entropyMax, 0.05);
  EXPECT_TRUE(outcome.apples.empty());
  EXPECT_EQ(outcome.preLabels.classes[0], core::ClassTable::standard().find("background")->id)
      << "no apple: background";
  EXPECT_TRUE(outcome.overlay.meshes.empty());
}

}  // namespace
}  // namespace pomeseg::widgets
