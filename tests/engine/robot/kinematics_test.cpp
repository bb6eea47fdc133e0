#include "engine/robot/kinematics.h"

#include "engine/core/random.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/joint_trajectory.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

namespace pomeseg::robot {
namespace {

const SawyerModel kModel;

JointVector joints(std::initializer_list<double> values) {
  JointVector q;
  int i = 0;
  for (const double v : values) {
    q[i++] = v;
  }
  return q;
}

// Reference values: docs/hardware.md, "Forward-kinematics check values".
TEST(SawyerFk, AllZeroMatchesTheReference) {
  const Eigen::Isometry3d hand = handPose(kModel, JointVector::Zero());
  EXPECT_NEAR((hand.translation() - Eigen::Vector3d(1.0155, 0.1603, 0.317)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((hand.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-3);
}

TEST(SawyerFk, NeutralMatchesTheReference) {
  const Eigen::Isometry3d hand = handPose(kModel, *SawyerModel::namedPose("neutral"));
  EXPECT_NEAR((hand.translation() - Eigen::Vector3d(0.4496, 0.1603, 0.2158)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((hand.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 2e-3);  // pointing down
}

TEST(SawyerFk, LinkOriginsAtZeroMatchTheReference) {
  const ChainFrames f = forwardKinematics(kModel, JointVector::Zero());
  const std::vector<Eigen::Vector3d> expected = {{0, 0, 0.08},           {0.081, 0.05, 0.317},  {0.221, 0.1925, 0.317},
                                                 {0.481, 0.1505, 0.317}, {0.606, 0.024, 0.317}, {0.881, 0.055, 0.317},
                                                 {0.991, 0.1603, 0.317}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR((f.links[i].translation() - expected[i]).norm(), 0.0, 1e-3) << "right_l" << i;
  }
  EXPECT_APPROX(f.frame("right_l3"), f.links[3]);
  EXPECT_APPROX(f.frame("base"), Eigen::Isometry3d::Identity());
}

TEST(SawyerModelTest, LimitsAndNamedPoses) {
  EXPECT_EQ(SawyerModel::jointNames()[6], "right_j6");
  EXPECT_DOUBLE_EQ(kModel.lowerLimits()[1], -3.8095);
  EXPECT_DOUBLE_EQ(kModel.upperLimits()[6], 4.7124);
  EXPECT_DOUBLE_EQ(kModel.velocityLimits()[0], 1.74);
  EXPECT_TRUE(kModel.withinLimits(*SawyerModel::namedPose("neutral")));
  EXPECT_TRUE(kModel.withinLimits(*SawyerModel::namedPose("shipping")));
  EXPECT_FALSE(SawyerModel::namedPose("dancing").has_value());
  JointVector q = JointVector::Zero();
  q[3] = 3.1;
  ASSERT_TRUE(kModel.limitViolation(q).has_value());
  EXPECT_NE(kModel.limitViolation(q)->find("right_j3"), std::string::npos);
  q[3] = std::nan("");
  EXPECT_NE(kModel.limitViolation(q)->find("not a finite"), std::string::npos);
  EXPECT_EQ(kModel.collisionShapes().size(), 16U);
}

TEST(SawyerJacobian, MatchesFiniteDifferences) {
  const JointVector q = joints({0.3, -0.9, 0.4, 1.6, -0.7, 0.9, 2.0});
  const Eigen::Isometry3d tool = CameraMount{}.handToCamera;
  const auto j = jacobian(kModel, q, tool);
  constexpr double h = 1e-6;
  for (int i = 0; i < kJoints; ++i) {
    JointVector qp = q;
    qp[i] += h;
    const Eigen::Isometry3d a = handPose(kModel, q) * tool;
    const Eigen::Isometry3d b = handPose(kModel, qp) * tool;
    const Eigen::Vector3d linear = (b.translation() - a.translation()) / h;
    const Eigen::AngleAxisd rot(b.linear() * a.linear().transpose());
    const Eigen::Vector3d angular = rot.angle() * rot.axis() / h;
    EXPECT_LT((j.block<3, 1>(0, i) - linear).norm(), 1e-5) << "joint " << i;
    EXPECT_LT((j.block<3, 1>(3, i) - angular).norm(), 1e-5) << "joint " << i;
  }
}

TEST(SawyerIk, RoundTripsRandomReachablePoses) {
  core::Rng rng(42);
  const Eigen::Isometry3d tool = CameraMount{}.handToCamera;
  int solved = 0;
  constexpr int kTrials = 40;
  for (int trial = 0; trial < kTrials; ++trial) {
    JointVector q;
    for (int k = 0; k < kJoints; ++k) {
      q[k] = rng.uniform(kModel.lowerLimits()[k] * 0.8, kModel.upperLimits()[k] * 0.8);
    }
    const Eigen::Isometry3d target = handPose(kModel, q) * tool;
    const IkResult result = solveIk(kModel, target, tool, {*SawyerModel::namedPose("neutral")});
    if (!result.success) {
      continue;
    }
    ++solved;
    EXPECT_TRUE(kModel.withinLimits(result.q));
    const Eigen::Isometry3d reached = handPose(kModel, result.q) * tool;
    EXPECT_LT((reached.translation() - target.translation()).norm(), 2e-4);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(), 2e-3);
  }
  // Every target came from a real configuration; a few near the limit margin may legitimately fail.
  EXPECT_GE(solved, kTrials * 9 / 10);
}

TEST(SawyerIk, PrefersASolutionNearTheSeed) {
  const JointVector q = joints({0.2, -0.8, 0.1, 1.5, -0.3, 0.8, 1.0});
  const Eigen::Isometry3d target = handPose(kModel, q);
  const IkResult result = solveIk(kModel, target, Eigen::Isometry3d::Identity(), {q + JointVector::Constant(0.05)});
  ASSERT_TRUE(result.success) << result.reason;
  EXPECT_LT((result.q - q).norm(), 0.2);
}

TEST(SawyerIk, ReportsUnreachablePoses) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.5, 0, 0);
  const IkResult result = solveIk(kModel, far, Eigen::Isometry3d::Identity(), {});
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.reason.find("no joint solution"), std::string::npos) << result.reason;
  EXPECT_GT(result.positionError, 1.0);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(solveIk(kModel, bad, Eigen::Isometry3d::Identity(), {}).success);
}

TEST(SawyerIk, HonoursTheStopToken) {
  std::stop_source stop;
  stop.request_stop();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.5, 0, 0);
  const IkResult result = solveIk(kModel, far, Eigen::Isometry3d::Identity(), {}, {}, stop.get_token());
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.reason, "cancelled");
}

TEST(StraightLineTrajectory, RespectsLimitsAndEndsAtRest) {
  const JointVector from = *SawyerModel::namedPose("neutral");
  const JointVector to = joints({0.5, -0.6, 0.3, 1.2, 0.4, 0.6, 2.5});
  const JointTrajectory t = straightLineTrajectory(kModel, from, to, 0.5, 0.1);
  ASSERT_GE(t.points.size(), 3U);
  EXPECT_DOUBLE_EQ(t.points.front().time, 0.0);
  EXPECT_APPROX(t.points.front().positions, from);
  EXPECT_APPROX(t.points.back().positions, to);
  EXPECT_LT(t.points.back().velocities->norm(), 1e-9);
  for (const auto& p : t.points) {
    EXPECT_TRUE((p.velocities->cwiseAbs().array() <= 0.5 * kModel.velocityLimits().array() + 1e-9).all());
    EXPECT_TRUE((p.accelerations->cwiseAbs().array() <= 0.5 * kModel.accelerationLimits().array() + 1e-6).all());
  }
}

}  // namespace
}  // namespace pomeseg::robot
