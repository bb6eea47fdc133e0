// Camera profiles: every model people use is there with a usable depth stream, a published noise source and a
// noise that grows with range; unknown names are refused listing the known ones.
#include "engine/core/camera_profile.h"

#include "engine/core/error.h"

#include <gtest/gtest.h>

namespace pomeseg::core {
namespace {

TEST(CameraProfiles, EveryProfileIsUsableAndSourced) {
  EXPECT_EQ(cameraProfileNames(), (std::vector<std::string>{"sr300", "d415", "d435", "l515", "azure-kinect-nfov",
                                                            "azure-kinect-1080p", "azure-kinect-wfov", "generic"}));
  for (const auto& p : cameraProfiles()) {
    EXPECT_FALSE(p.depth.problem().has_value()) << p.name;
    EXPECT_FALSE(p.noiseSource.empty()) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
    EXPECT_LT(p.minRange, p.typicalRange) << p.name;
    EXPECT_LT(p.typicalRange, p.maxRange) << p.name;
    EXPECT_GT(p.depthSigma(p.minRange), 0.0) << p.name;
    EXPECT_GT(p.depthSigma(2.0), p.depthSigma(1.0)) << p.name << ": noise grows with range";
  }
}

TEST(CameraProfiles, NoiseMatchesItsStatedSources) {
  // Active stereo: z²·0.08 / (f·B) — D435 (427 px, 50 mm) 3.7 mm at 1 m; D415 (665 px, 55 mm) 2.2 mm.
  EXPECT_NEAR(cameraProfile("d435", "t").depthSigma(1.0), 0.0037, 0.0001);
  EXPECT_NEAR(cameraProfile("d415", "t").depthSigma(1.0), 0.0022, 0.0001);
  // The SR300's calibrated k·z² (6 mm at 1 m) and the Azure Kinect's few millimetres at 1–2 m.
  EXPECT_NEAR(cameraProfile("sr300", "t").depthSigma(1.0), 0.006, 1e-9);
  EXPECT_NEAR(cameraProfile("azure-kinect-nfov", "t").depthSigma(1.5), 0.0027, 0.0001);
  EXPECT_EQ(cameraProfile("sr300", "t").depth, sr300Intrinsics());
  EXPECT_FALSE(cameraProfile("sr300", "t").worksInSunlight);
  EXPECT_TRUE(cameraProfile("d435", "t").worksInSunlight);
}

TEST(CameraProfiles, UnknownNamesAreRefusedListingTheKnownOnes) {
  EXPECT_FALSE(findCameraProfile("kinect-v9").has_value());
  try {
    (void)cameraProfile("kinect-v9", "intrinsics.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("intrinsics.json"), std::string::npos) << what;
    EXPECT_NE(what.find("kinect-v9"), std::string::npos) << what;
    EXPECT_NE(what.find("azure-kinect-nfov"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace pomeseg::core
