// Each camera profile simulated: its resolution, range and σ(z), measured on rendered frames of a plate; the row rig
// places its cameras at the standoff it is given.
#include "engine/sim/camera_simulation.h"

#include "engine/core/error.h"
#include "engine/sim/row_simulation.h"
#include "engine/sim/scene_spec.h"
#include "tests/engine/sim/sim_test_scenes.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::sim {
namespace {

/// σ of the depth error over the central half of the image (m).
double centreSigma(const RenderedFrame& f, const core::CameraIntrinsics& k) {
  double sum = 0;
  double sum2 = 0;
  std::size_t n = 0;
  for (int v = k.height / 4; v < 3 * k.height / 4; ++v) {
    for (int u = k.width / 4; u < 3 * k.width / 4; ++u) {
      if (const auto raw = f.depth.at(u, v); raw != 0) {
        const double e = raw * k.depthScale - f.trueDepth.at(u, v);
        sum += e;
        sum2 += e * e;
        ++n;
      }
    }
  }
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
}

class ProfileNoise : public testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(ProfileNoise, FramesHaveTheProfilesResolutionAndNoise) {
  const auto [name, z] = GetParam();
  const core::CameraProfile profile = core::cameraProfile(name, "test");
  SimulatedCamera camera = simulatedCamera(profile);
  // Independent noise only, to compare with σ(z) (ripple and biases are tested with the SR300 model).
  camera.noise.correlatedNoiseRatio = 0.0;
  camera.noise.rangeBiasK = 0.0;
  camera.noise.incidenceBiasK = 0.0;
  EXPECT_EQ(camera.intrinsics.width, profile.depth.width);
  EXPECT_EQ(camera.noise.maxRange, profile.maxRange);
  const Sr300Simulator sensor(test::plateScene(z), camera.intrinsics, camera.noise, test::indoorLight());
  const RenderedFrame f = sensor.render(test::frontCamera(), 5);
  EXPECT_EQ(f.depth.width, profile.depth.width);
  EXPECT_EQ(f.depth.height, profile.depth.height);
  const double expected = std::hypot(profile.depthSigma(z), profile.depth.depthScale / std::sqrt(12.0));
  EXPECT_NEAR(centreSigma(f, camera.intrinsics), expected, 0.08 * expected) << name << " at " << z << " m";
}

INSTANTIATE_TEST_SUITE_P(Profiles, ProfileNoise,
                         testing::Values(std::pair{"d435", 1.4}, std::pair{"d415", 1.2},
                                         std::pair{"azure-kinect-nfov", 1.5}, std::pair{"l515", 1.0}));

TEST(ProfileSimulation, OutOfRangeSurfacesGiveNoDepth) {
  const SimulatedCamera camera = simulatedCamera(core::cameraProfile("azure-kinect-nfov", "test"));
  const Sr300Simulator sensor(test::plateScene(0.4), camera.intrinsics, camera.noise, test::indoorLight());
  const RenderedFrame f = sensor.render(test::frontCamera(), 5);
  std::size_t valid = 0;
  for (const auto d : f.depth.data) {
    valid += d != 0 ? 1 : 0;
  }
  EXPECT_EQ(valid, 0U) << "0.4 m is nearer than the NFOV mode's 0.5 m";
}

TEST(RowSimulation, CamerasStandAtTheStandoffFromTheCanopy) {
  const SceneSpec spec = loadPreset("trellis-demo", pomeseg::test::datasets());
  SimulationOptions options;
  options.views = 3;
  options.seed = 3;
  const SimulatedCamera camera = simulatedCamera(core::cameraProfile("d435", "test"));
  options.intrinsics = camera.intrinsics;
  options.noise = camera.noise;
  RowRig rig;
  rig.standoff = 1.5;
  const SimulatedSession s = simulateRowSession(spec, options, rig);
  ASSERT_EQ(s.views.size(), 3U);
  const double canopy = trueAim(spec).canopyX;
  for (const auto& v : s.views) {
    EXPECT_NEAR(canopy - v.truePose.translation().x(), 1.5, 1e-9);
    EXPECT_EQ(v.frame.depth.width, 848);
    const double moved = (v.reportedPose.translation() - v.truePose.translation()).norm();
    EXPECT_GT(moved, 0.0) << "reported poses carry the rig's error";
    EXPECT_LT(moved, 0.02);
  }
  EXPECT_EQ(s.visibleFractions.size(), s.scene->apples.size());
  EXPECT_THROW((void)simulateRowSession(spec, options, RowRig{0.0, 0.3, 0.1}), core::InputError);
}

}  // namespace
}  // namespace pomeseg::sim
