#include "engine/core/pose.h"
#include "engine/planning/collision_checker.h"
#include "engine/planning/collision_free_ik.h"
#include "engine/planning/distance_field.h"
#include "engine/planning/obstacle_cost.h"
#include "tests/engine/planning/planning_fixture.h"

#include <gtest/gtest.h>

#include <random>

namespace pomeseg::planning {
namespace {

const robot::JointVector kNeutral = *robot::SawyerModel::namedPose("neutral");

TEST(CollisionChecker, NeutralAndZeroPosesAreFreeAndAFoldedArmHitsItself) {
  const auto& demo = test::demoPlanning();
  EXPECT_FALSE(demo.context.checker->inCollision(kNeutral)) << demo.context.checker->check(kNeutral).what;
  // The zero pose stretches the arm 1 m forward: into this scene's canopy, but free in an empty one.
  EXPECT_TRUE(demo.context.checker->inCollision(robot::JointVector::Zero()));
  const CollisionChecker empty(demo.body, PlanningScene{});
  EXPECT_FALSE(empty.inCollision(robot::JointVector::Zero())) << empty.check(robot::JointVector::Zero()).what;
  robot::JointVector folded = kNeutral;
  folded[3] = 2.9;  // elbow folded back onto the shoulder
  folded[1] = -2.5;
  EXPECT_TRUE(demo.context.checker->inCollision(folded));
}

TEST(CollisionChecker, ArmReachingIntoTheTrellisCollidesWithTheEnvironment) {
  const auto& demo = test::demoPlanning();
  // Hand straight forward at the canopy's height, 0.9 m out: inside the leaves and wires.
  const robot::SawyerModel model;
  robot::CameraMount mount;
  const core::Pose target = core::lookAt({0.9, 0.0, 0.0}, {1.5, 0.0, 0.0}, Eigen::Vector3d::UnitZ());
  const robot::IkResult ik = robot::solveIk(model, target, mount.handToCamera, {kNeutral});
  ASSERT_TRUE(ik.success) << ik.reason;
  const CollisionReport r = demo.context.checker->check(ik.q);
  EXPECT_TRUE(r.collision);
  EXPECT_NE(r.what.find("environment"), std::string::npos) << r.what;
}

TEST(CollisionChecker, OutOfLimitSegmentsAreRejected) {
  const auto& demo = test::demoPlanning();
  robot::JointVector beyond = kNeutral;
  beyond[0] = 4.0;
  const CollisionReport r = demo.context.checker->checkSegment(kNeutral, beyond);
  EXPECT_TRUE(r.collision);
}

TEST(DistanceField, MatchesTheSceneDistanceAwayFromVoxelCorners) {
  const auto& demo = test::demoPlanning();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-0.4, 1.3);
  std::uniform_real_distribution<double> y(-1.0, 1.0);
  std::uniform_real_distribution<double> z(-0.9, 1.2);
  int compared = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const double exact = demo.planningScene.signedDistance(p);
    if (exact > 0.45) {
      continue;  // the field clamps far distances
    }
    ++compared;
    // Grid interpolation and the EDT's voxel approximation: within a cell and a half-voxel.
    EXPECT_NEAR(demo.context.field->distance(p), exact, 0.025 + 0.5 * demo.planningScene.canopyVoxel) << p.transpose();
  }
  EXPECT_GT(compared, 100);
}

TEST(DistanceField, GradientPointsAwayFromTheFloor) {
  const auto& demo = test::demoPlanning();
  Eigen::Vector3d g;
  const double d = demo.context.field->distance({0.0, 0.6, -0.8}, &g);
  EXPECT_NEAR(d, 0.12, 0.03);
  EXPECT_GT(g.z(), 0.9);
}

TEST(ObstacleCost, JacobianMatchesFiniteDifferences) {
  const auto& demo = test::demoPlanning();
  ObstacleCost cost(*demo.body, *demo.context.field);
  robot::JointVector q = kNeutral;
  q[1] = 0.3;
  const auto clearances = cost.evaluate(q, true);
  for (int j = 0; j < robot::kJoints; ++j) {
    robot::JointVector qp = q;
    qp[j] += 1e-5;
    const auto shifted = cost.evaluate(qp, false);
    for (std::size_t s = 0; s < clearances.size(); s += 5) {
      const double numeric = (shifted[s].distance - clearances[s].distance) / 1e-5;
      EXPECT_NEAR(numeric, clearances[s].gradient[j], 0.05 + 0.05 * std::abs(numeric))
          << "joint " << j << " sphere " << s;
    }
  }
}

TEST(CollisionFreeIk, FindsAPostureThatIsFreeOrSaysWhy) {
  const auto& demo = test::demoPlanning();
  const robot::SawyerModel model;
  robot::CameraMount mount;
  const core::Pose target = core::lookAt({0.42, 0.0, 0.3}, {1.2, 0.0, 0.3}, Eigen::Vector3d::UnitZ());
  const robot::IkResult ik = collisionFreeIk(model, target, mount.handToCamera, *demo.context.checker, {kNeutral});
  ASSERT_TRUE(ik.success) << ik.reason;
  EXPECT_FALSE(demo.context.checker->inCollision(ik.q));
  const core::Pose inside = core::lookAt({0.9, 0.0, 0.0}, {1.5, 0.0, 0.0}, Eigen::Vector3d::UnitZ());
  const robot::IkResult blocked =
      collisionFreeIk(model, inside, mount.handToCamera, *demo.context.checker, {kNeutral}, 3);
  EXPECT_FALSE(blocked.success);
  EXPECT_FALSE(blocked.reason.empty());
}

}  // namespace
}  // namespace pomeseg::planning
