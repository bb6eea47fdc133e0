// Ground truth consistency: label images against the scene's geometry, on the default scene.
#include "engine/core/intrinsics.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace pomeseg::sim {
namespace {

class GroundTruth : public testing::Test {
 protected:
  void SetUp() override {
    scene = std::make_shared<const Scene>(generateScene(loadPreset("trellis-demo", pomeseg::test::datasets()), 1));
    // A camera 0.45 m in front of the canopy, looking at the trellis like the scan views.
    camera = core::lookAt(Eigen::Vector3d(0.37, 0.0, 0.35), Eigen::Vector3d(1.0, 0.0, 0.35), Eigen::Vector3d::UnitZ());
  }
  [[nodiscard]] Eigen::Vector3d pointAt(int u, int v, double z) const {
    const auto k = core::sr300Intrinsics();
    return camera * (k.ray(u, v) * z);
  }
  std::shared_ptr<const Scene> scene;
  core::Pose camera;
};

TEST_F(GroundTruth, LabelledPixelsLieOnTheirObjects) {
  SensorNoise off;
  off.enabled = false;
  const Sr300Simulator sensor(scene, core::sr300Intrinsics(), off);
  const RenderedFrame f = sensor.render(camera, 1);
  std::map<std::uint16_t, int> pixelsPerApple;
  int checked = 0;
  for (int v = 0; v < f.labels.height; v += 2) {
    for (int u = 0; u < f.labels.width; u += 2) {
      const std::uint16_t id = f.labels.at(u, v);
      const float z = f.trueDepth.at(u, v);
      if (id == 0) {
        EXPECT_EQ(z, 0.F);
        continue;
      }
      const SceneObject* object = scene->objectByInstance(id);
      ASSERT_NE(object, nullptr) << "label " << id << " is not an instance of the scene";
      if (object->cls != ObjectClass::Apple) {
        continue;
      }
      ++pixelsPerApple[id];
      const AppleTruth& apple = scene->apples[id - 1];
      const Shape& shape = scene->shapes[apple.shape];
      const Eigen::Vector3d p = pointAt(u, v, z);
      const Eigen::Vector3d local =
          (shape.axes.cast<double>().transpose() * (p - apple.centre)).cwiseQuotient(apple.radii);
      EXPECT_NEAR(local.norm(), 1.0, 0.01) << "pixel " << u << "," << v << " labelled apple " << id;
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GE(pixelsPerApple.size(), 2U) << "a front view of the demo trellis shows apples (each one checked above)";
}

TEST_F(GroundTruth, NoisyDepthStaysNearTheTruthAwayFromEdges) {
  const Sr300Simulator sensor(scene, core::sr300Intrinsics());
  const RenderedFrame f = sensor.render(camera, 2);
  int inside = 0;
  int far = 0;
  for (int v = 1; v + 1 < f.depth.height; v += 3) {
    for (int u = 1; u + 1 < f.depth.width; u += 3) {
      const float z = f.trueDepth.at(u, v);
      if (f.depth.at(u, v) == 0 || z <= 0.F) {
        continue;
      }
      bool edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const float n = f.trueDepth.at(u + du, v + dv);
        edge = edge || n <= 0.F || std::abs(n - z) > 0.02F;
      }
      if (edge) {
        continue;
      }
      ++inside;
      // In full sun the depth is noisier (the SR300's pattern washes out): bound by the sunlit sigma.
      const double sigma = sensor.noise().depthNoiseK * (1.0 + sensor.noise().sunlitNoiseGain) * z * z;
      far += std::abs(f.depth.at(u, v) * sensor.intrinsics().depthScale - z) > 5.0 * sigma + 1e-4 ? 1 : 0;
    }
  }
  EXPECT_GT(inside, 5000);
  EXPECT_LT(far, inside / 1000 + 1) << far << " of " << inside << " interior pixels are more than 5 sigma off";
}

TEST_F(GroundTruth, EveryLabelIsAKnownInstanceAndSkyHasNoDepth) {
  const Sr300Simulator sensor(scene, core::sr300Intrinsics());
  const RenderedFrame f = sensor.render(camera, 3);
  std::set<std::uint16_t> labels(f.labels.data.begin(), f.labels.data.end());
  for (const std::uint16_t id : labels) {
    if (id != 0) {
      EXPECT_NE(scene->objectByInstance(id), nullptr) << id;
    }
  }
  for (std::size_t i = 0; i < f.labels.data.size(); ++i) {
    if (f.labels.data[i] == 0) {
      ASSERT_EQ(f.depth.data[i], 0) << "pixel " << i;
    }
  }
}

}  // namespace
}  // namespace pomeseg::sim
