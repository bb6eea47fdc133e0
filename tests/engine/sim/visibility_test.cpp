#include "engine/sim/visibility.h"

#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::sim {
namespace {

class Visibility : public testing::Test {
 protected:
  Scene scene = generateScene(loadPreset("single-apple", pomeseg::test::datasets()), 1);
  RayCaster caster{scene};
  Eigen::Vector3d centre = scene.apples[0].centre;
  [[nodiscard]] double fraction(const std::vector<core::Pose>& cameras) const {
    return appleVisibleFractions(caster, core::sr300Intrinsics(), cameras, 0.2, 1.5, 2000).at(0);
  }
};

TEST_F(Visibility, OneCameraSeesTheNearHemisphereLessTheLimb) {
  const Eigen::Vector3d eye = centre - Eigen::Vector3d(0.5, 0, 0);
  // From distance d a sphere of radius r shows a cap of (1 - r/d) / 2 of its surface: 0.46.
  const double f = fraction({core::lookAt(eye, centre, Eigen::Vector3d::UnitZ())});
  EXPECT_NEAR(f, 0.5 * (1.0 - 0.04 / 0.5), 0.03);
}

TEST_F(Visibility, OppositeCamerasSeeNearlyAll) {
  const core::Pose front = core::lookAt(centre - Eigen::Vector3d(0.5, 0, 0), centre, Eigen::Vector3d::UnitZ());
  const core::Pose back = core::lookAt(centre + Eigen::Vector3d(0.5, 0, 0), centre, Eigen::Vector3d::UnitZ());
  EXPECT_GT(fraction({front, back}), 0.85);
}

TEST_F(Visibility, CamerasLookingAwayOrTooFarSeeNothing) {
  const Eigen::Vector3d eye = centre - Eigen::Vector3d(0.5, 0, 0);
  EXPECT_EQ(fraction({core::lookAt(eye, eye - Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ())}), 0.0);
  const Eigen::Vector3d farEye = centre - Eigen::Vector3d(1.8, 0, 0);
  EXPECT_EQ(fraction({core::lookAt(farEye, centre, Eigen::Vector3d::UnitZ())}), 0.0);
  EXPECT_EQ(fraction({}), 0.0);
}

}  // namespace
}  // namespace pomeseg::sim
