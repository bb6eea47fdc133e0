#include "engine/perception/back_projection.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/sim/sr300_simulator.h"
#include "tests/engine/planning/planning_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pomeseg::planning {
namespace {

const robot::JointVector kNeutral = *robot::SawyerModel::namedPose("neutral");

core::PointCloud snapshotOfTheRow(double yawDeg) {
  const auto& demo = test::demoPlanning();
  const auto scene = std::make_shared<const sim::Scene>(demo.scene);
  const sim::Sr300Simulator sensor(scene, core::sr300Intrinsics());
  const double yaw = yawDeg * std::numbers::pi / 180.0;
  const Eigen::Vector3d eye(0.42, 0.0, 0.3);
  const core::Pose camera =
      core::lookAt(eye, eye + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0), Eigen::Vector3d::UnitZ());
  const sim::RenderedFrame frame = sensor.render(camera, 7);
  return perception::backProject(frame.depth, &frame.color, core::sr300Intrinsics(), camera);
}

TEST(TrellisPlane, RansacFindsTheRowFacingTheRobot) {
  const auto plane = fitTrellisPlane(snapshotOfTheRow(0.0));
  ASSERT_TRUE(plane.has_value());
  EXPECT_GT(plane->normal.dot(-Eigen::Vector3d::UnitX()), std::cos(8.0 * std::numbers::pi / 180.0))
      << plane->normal.transpose();
  EXPECT_NEAR(plane->point.x(), 0.85, 0.1);
  EXPECT_NEAR(plane->vineAngleDeg, 0.0, 8.0);
  EXPECT_GT(plane->inliers, 1000U);
  EXPECT_LT(plane->extentZ.x(), plane->extentZ.y());
}

TEST(TrellisPlane, NoVerticalPlaneInAFloorOrAnEmptyCloud) {
  EXPECT_FALSE(fitTrellisPlane(core::PointCloud{}).has_value());
  core::PointCloud floor;
  for (int i = 0; i < 100; ++i) {
    for (int k = 0; k < 100; ++k) {
      floor.points.emplace_back(0.01F * i, 0.01F * k - 0.5F, -0.9F);
    }
  }
  EXPECT_FALSE(fitTrellisPlane(floor).has_value());
}

TEST(ViewCandidates, LieOnTheSphereFacingTheRowAndAreMostlyReachable) {
  const auto& demo = test::demoPlanning();
  TrellisPlane plane;
  plane.point = {0.82, 0.0, 0.35};
  plane.extentZ = {-0.4, 1.1};
  ViewSphereOptions options;
  options.candidates = 40;
  const auto candidates =
      viewCandidates(plane, options, demo.body->model(), demo.body->mount(), *demo.context.checker, kNeutral);
  ASSERT_EQ(candidates.size(), 40U);
  const Eigen::Vector3d centre =
      Eigen::Vector3d(0.82, 0.0, 0.35) + Eigen::Vector3d::UnitX() * (options.radius - options.standoff);
  int reachable = 0;
  for (const auto& c : candidates) {
    EXPECT_NEAR((c.camera.translation() - centre).norm(), options.radius, 1e-9);
    EXPECT_GT(c.camera.linear().col(2).dot(Eigen::Vector3d::UnitX()), 0.7);  // looks at the row
    EXPECT_GT(c.distance, 0.2);
    EXPECT_LT(c.distance, 1.5);
    if (c.reachable) {
      ++reachable;
      EXPECT_FALSE(demo.context.checker->inCollision(c.joints));
      const core::Pose reached = robot::cameraPose(demo.body->model(), c.joints, demo.body->mount());
      EXPECT_LT((reached.translation() - c.camera.translation()).norm(), 1e-3);
    } else {
      EXPECT_FALSE(c.why.empty());
    }
  }
  EXPECT_GT(reachable, 20);
}

ViewCandidate candidateAt(const Eigen::Vector3d& eye) {
  ViewCandidate c;
  c.camera = core::lookAt(eye, eye + Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  c.reachable = true;
  return c;
}

TEST(SelectView, FarthestPicksThePoseFarthestFromThePast) {
  std::vector<ViewCandidate> c{candidateAt({0.4, 0.0, 0.3}), candidateAt({0.4, 0.3, 0.3}),
                               candidateAt({0.4, -0.1, 0.3})};
  SelectionInput input;
  input.history = {c[0].camera};
  EXPECT_EQ(selectView(c, ViewSelection::Farthest, input), 1U);
  c[1].reachable = false;
  EXPECT_EQ(selectView(c, ViewSelection::Farthest, input), 2U);
  for (auto& k : c) {
    k.reachable = false;
  }
  EXPECT_FALSE(selectView(c, ViewSelection::Farthest, input).has_value());
}

TEST(SelectView, InformationPrefersTheViewThatSeesUnoccludedInterest) {
  // Interest 0.5 m in front of candidate 0; candidate 1 looks past it.
  std::vector<ViewCandidate> c{candidateAt({0.4, 0.0, 0.3}), candidateAt({0.4, 0.8, 0.3})};
  SelectionInput input;
  input.explorationWeight = 0.0;
  for (int i = 0; i < 20; ++i) {
    input.interest.push_back({Eigen::Vector3f(0.9F, 0.01F * i, 0.3F), Eigen::Vector3f::Zero(), 1.0F});
  }
  EXPECT_EQ(selectView(c, ViewSelection::Information, input), 0U);
  EXPECT_GT(c[0].score, c[1].score);
  // A wall of map points between candidate 0 and the interest hides it; candidate 1's own interest wins.
  core::PointCloud wall;
  for (int i = -20; i <= 20; ++i) {
    for (int k = -20; k <= 20; ++k) {
      wall.points.emplace_back(0.7F, 0.01F * i, 0.3F + 0.01F * k);
    }
  }
  input.interest.push_back({Eigen::Vector3f(0.9F, 0.8F, 0.3F), Eigen::Vector3f::Zero(), 5.0F});
  input.map = &wall;
  EXPECT_EQ(selectView(c, ViewSelection::Information, input), 1U) << c[0].score << " " << c[1].score;
  // Interest facing away from a camera does not count for it.
  input.map = nullptr;
  input.interest = {{Eigen::Vector3f(0.9F, 0.0F, 0.3F), Eigen::Vector3f(1.0F, 0.0F, 0.0F), 1.0F}};
  (void)selectView(c, ViewSelection::Information, input);
  EXPECT_DOUBLE_EQ(c[0].score, 0.0);
}

TEST(ViewSelection, NamesRoundTrip) {
  EXPECT_EQ(viewSelectionFromName("farthest"), ViewSelection::Farthest);
  EXPECT_EQ(viewSelectionFromName("information"), ViewSelection::Information);
  EXPECT_FALSE(viewSelectionFromName("random").has_value());
  EXPECT_STREQ(viewSelectionName(ViewSelection::Information), "information");
}

}  // namespace
}  // namespace pomeseg::planning
