// Processing defaults that follow the camera: derived from the profile and working distance, stated in a report,
// round-tripped through the run configuration, and always overridden by explicit values.
#include "engine/scan/camera_defaults.h"

#include "engine/core/error.h"
#include "engine/scan/run_config.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::scan {
namespace {

TEST(CameraDefaults, TheSr300AtItsTypicalRangeKeepsTheDefaults) {
  EXPECT_EQ(runConfigToJson(cameraDefaults({"sr300", 0.0}, "t")), runConfigToJson());
  EXPECT_EQ(runConfigToJson(cameraDefaults({"", 0.0}, "t")), runConfigToJson());
}

TEST(CameraDefaults, FollowTheProfilesNoiseAndTheWorkingDistance) {
  const RunConfig near = cameraDefaults({"azure-kinect-nfov", 1.0}, "t");
  const RunConfig far = cameraDefaults({"d435", 1.4}, "t");
  const double sigma = core::cameraProfile("d435", "t").depthSigma(1.4);  // 7.3 mm
  EXPECT_NEAR(far.pipeline.mapVoxel, std::min(0.008, sigma), 1e-9);
  EXPECT_EQ(far.pipeline.viewVoxel, far.pipeline.mapVoxel);
  EXPECT_GT(far.pipeline.mapVoxel, near.pipeline.mapVoxel) << "noisier depth, larger voxels";
  EXPECT_NEAR(far.pipeline.rangeMax, 2.0, 1e-9) << "working distance + 0.6 m";
  EXPECT_NEAR(far.segmentation.sampler.model.noiseSigma, 0.5 * sigma, 1e-9);
  EXPECT_GE(far.pipeline.registration.distances.back(), 2 * sigma);
  EXPECT_GE(far.pipeline.registration.maxRmsResidual, 0.8 * sigma);
  EXPECT_GE(far.pipeline.supervoxels.seedResolution, 0.025);
  EXPECT_NEAR(far.pipeline.depthSmoothing.rangeSigma, 3 * sigma, 1e-12) << "each view's depth is smoothed";
  EXPECT_EQ(near.pipeline.depthSmoothing.rangeSigma, 0.0) << "not below 4 mm of noise (it merges touching apples)";
  const RunConfig defaults;
  EXPECT_EQ(defaults.pipeline.depthSmoothing.rangeSigma, 0.0) << "not for the SR300 at 0.3-0.5 m";
  EXPECT_TRUE(std::is_sorted(far.pipeline.registration.distances.rbegin(), far.pipeline.registration.distances.rend()))
      << "coarse to fine";
  const nlohmann::json report = cameraDefaultsReport({"d435", 1.4}, "t");
  EXPECT_EQ(report["profile"], "d435");
  EXPECT_NEAR(report["depth_sigma_m"].get<double>(), sigma, 1e-12);
  EXPECT_EQ(report["derived"]["map_voxel"].get<double>(), far.pipeline.mapVoxel);
  EXPECT_EQ(cameraDefaultsReport({"d435", 0.0}, "t")["working_distance_m"], 1.0) << "the profile's typical range";
}

TEST(CameraDefaults, TheDocumentsCameraSetsDefaultsAndExplicitValuesWin) {
  const auto doc = nlohmann::json::parse(R"({"camera": {"profile": "d435", "working_distance": 1.4},
                                             "map": {"voxel": 0.004},
                                             "segmentation": {"sweeps": 50}})");
  const RunConfig c = runConfigFromJson(doc, "run.json");
  EXPECT_EQ(c.camera.profile, "d435");
  EXPECT_EQ(c.pipeline.mapVoxel, 0.004) << "explicit";
  EXPECT_EQ(c.pipeline.viewVoxel, cameraDefaults({"d435", 1.4}, "t").pipeline.viewVoxel) << "derived";
  EXPECT_EQ(c.segmentation.sampler.model.noiseSigma,
            cameraDefaults({"d435", 1.4}, "t").segmentation.sampler.model.noiseSigma);
  EXPECT_EQ(c.segmentation.sampler.sweeps, 50);
  // Written and read again: the same configuration.
  EXPECT_EQ(runConfigToJson(runConfigFromJson(runConfigToJson(c), "again")), runConfigToJson(c));
}

TEST(CameraDefaults, BadCameraObjectsNameTheField) {
  const auto expectError = [](const std::string& text, const std::string& part) {
    try {
      (void)runConfigFromText(text, "run.json");
      ADD_FAILURE() << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("run.json"), std::string::npos) << e.what();
    }
  };
  expectError(R"({"camera": "d435"})", "camera");
  expectError(R"({"camera": {"profile": 3}})", "profile");
  expectError(R"({"camera": {"profile": "kinect-v9"}})", "kinect-v9");
  expectError(R"({"camera": {"profile": "d435", "working_distance": -1}})", "working_distance");
  expectError(R"({"camera": {"profile": "sr300", "working_distance": 3.0}})", "outside");
  expectError(R"({"camera": {"profile": "d435", "lens": "wide"}})", "lens");
  // Within the camera's range but too far for the pipeline's settings (found by run_config_fuzzer: the derived
  // smoothing range was one the document's own reader refuses, so the run's written configuration did not read back).
  expectError(R"({"camera": {"profile": "d435", "working_distance": 5.2}})", "the d435 at 520 cm");
  expectError(R"({"camera": {"profile": "d435", "working_distance": 5.2}})", "too far for the pipeline");
}

TEST(CameraDefaults, EveryProfilesDefaultsReadBackAsWritten) {
  for (const core::CameraProfile& profile : core::cameraProfiles()) {
    for (const double distance : {profile.minRange, profile.typicalRange}) {
      RunConfig config;
      try {
        config = runConfigFromJson({{"camera", {{"profile", profile.name}, {"working_distance", distance}}}}, "run");
      } catch (const core::InputError& e) {
        ADD_FAILURE() << profile.name << " at " << distance << " m: " << e.what();
        continue;
      }
      const nlohmann::json written = runConfigToJson(config);
      EXPECT_EQ(runConfigToJson(runConfigFromJson(written, "written")), written) << profile.name << " at " << distance;
    }
  }
}

}  // namespace
}  // namespace pomeseg::scan
