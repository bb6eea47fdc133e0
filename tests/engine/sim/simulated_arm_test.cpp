// The simulated Sawyer against the Intera joint trajectory action server's rules.
#include "engine/sim/simulated_arm.h"

#include "engine/robot/joint_trajectory.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

#include <thread>

namespace pomeseg::sim {
namespace {

using robot::ExecutionCode;
using robot::ExecutionResult;
using robot::JointTrajectory;
using robot::JointVector;
using robot::SawyerModel;

class Jtas : public testing::Test {
 protected:
  SimulatedArm arm;
  const JointVector start = *SawyerModel::namedPose("neutral");
  JointVector goal = [] {
    JointVector g = *SawyerModel::namedPose("neutral");
    g[0] += 0.6;
    g[3] -= 0.4;
    g[6] -= 1.0;
    return g;
  }();
  [[nodiscard]] JointTrajectory move(double speed = 0.5) const {
    return robot::straightLineTrajectory(arm.model(), arm.joints(), goal, speed);
  }
};

TEST_F(Jtas, ExecutesAValidTrajectory) {
  const ExecutionResult r = arm.execute(move());
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((arm.joints() - goal).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT(arm.velocities().cwiseAbs().maxCoeff(), 0.25);
  EXPECT_LT(r.maxPathError, 0.02);
  EXPECT_GT(r.duration, move().duration() * 0.99);
  EXPECT_GT(arm.time(), 0.0);
}

TEST_F(Jtas, RejectsAFirstPointFarFromTheCurrentState) {
  JointTrajectory t = move();
  for (auto& p : t.points) {
    p.positions[2] += 0.25;  // 0.25 rad > the 0.2 rad tolerance
  }
  const ExecutionResult r = arm.execute(t);
  EXPECT_EQ(r.code, ExecutionCode::InvalidGoal);
  EXPECT_NE(r.reason.find("right_j2"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("0.2"), std::string::npos) << r.reason;
  EXPECT_APPROX(arm.joints(), start) << "a rejected goal must not move the arm";
}

TEST_F(Jtas, AcceptsAFirstPointWithinTheTolerance) {
  JointTrajectory t = move();
  t.points.front().positions[1] += 0.15;
  EXPECT_TRUE(arm.execute(t).ok());
}

TEST_F(Jtas, RejectsNonIncreasingTimes) {
  JointTrajectory t = move();
  t.points[3].time = t.points[2].time;
  const ExecutionResult r = arm.execute(t);
  EXPECT_EQ(r.code, ExecutionCode::InvalidGoal);
  EXPECT_NE(r.reason.find("point 3"), std::string::npos) << r.reason;
}

TEST_F(Jtas, RejectsBadJointNames) {
  JointTrajectory t = move();
  t.jointNames[4] = "left_j4";
  EXPECT_EQ(arm.execute(t).code, ExecutionCode::InvalidJoints);
  t.jointNames.pop_back();
  EXPECT_EQ(arm.execute(t).code, ExecutionCode::InvalidJoints);
}

TEST_F(Jtas, AcceptsJointsInAnotherOrder) {
  JointTrajectory t = move();
  std::swap(t.jointNames[0], t.jointNames[6]);
  for (auto& p : t.points) {
    std::swap(p.positions[0], p.positions[6]);
    std::swap((*p.velocities)[0], (*p.velocities)[6]);
    std::swap((*p.accelerations)[0], (*p.accelerations)[6]);
  }
  const ExecutionResult r = arm.execute(t);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((arm.joints() - goal).cwiseAbs().maxCoeff(), 2e-3);
}

TEST_F(Jtas, RejectsPositionsOutsideTheLimitsAndNonFiniteValues) {
  JointTrajectory t = move();
  t.points.back().positions[3] = 3.2;
  ExecutionResult r = arm.execute(t);
  EXPECT_EQ(r.code, ExecutionCode::InvalidGoal);
  EXPECT_NE(r.reason.find("right_j3"), std::string::npos) << r.reason;
  t = move();
  (*t.points[2].velocities)[1] = std::nan("");
  EXPECT_EQ(arm.execute(t).code, ExecutionCode::InvalidGoal);
  t.points.clear();
  EXPECT_EQ(arm.execute(t).code, ExecutionCode::InvalidGoal);
}

TEST_F(Jtas, AbortsWhenTheArmCannotFollow) {
  // Three times faster than the velocity limits: the servo lags past the 0.2 rad path tolerance.
  JointTrajectory t = move();
  for (auto& p : t.points) {
    p.time /= 6.0;
    *p.velocities *= 6.0;
    *p.accelerations *= 36.0;
  }
  const ExecutionResult r = arm.execute(t);
  EXPECT_EQ(r.code, ExecutionCode::PathToleranceViolated);
  EXPECT_NE(r.reason.find("path tolerance"), std::string::npos) << r.reason;
  EXPECT_LT(arm.velocities().cwiseAbs().maxCoeff(), 1e-2) << "the arm brakes to rest after an abort";
}

TEST_F(Jtas, AStopRequestPreemptsAndBrakes) {
  std::stop_source stop;
  int steps = 0;
  const ExecutionResult r = arm.execute(move(0.3), stop.get_token(), [&](double t, const JointVector&) {
    if (++steps == 50 || t > 10.0) {
      stop.request_stop();
    }
  });
  EXPECT_EQ(r.code, ExecutionCode::Preempted);
  EXPECT_LT(arm.velocities().cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_GT((arm.joints() - goal).norm(), 0.1) << "stopped before the goal";
}

TEST_F(Jtas, StatusIsReadableWhileMoving) {
  std::atomic<bool> done{false};
  std::jthread reader([&] {
    while (!done) {
      (void)arm.joints();
      (void)arm.time();
    }
  });
  EXPECT_TRUE(arm.execute(move()).ok());
  done = true;
}

TEST(FkErrorTest, PerturbsByTheConfiguredAmount) {
  const core::Pose truth =
      core::lookAt(Eigen::Vector3d(0.4, 0.1, 0.3), Eigen::Vector3d(1, 0, 0.3), Eigen::Vector3d::UnitZ());
  const FkError error{0.005, 0.5 * M_PI / 180.0, 3};
  for (std::uint64_t view = 0; view < 5; ++view) {
    const core::Pose reported = reportedPose(truth, error, view);
    const core::PoseDifference d = core::poseDifference(truth, reported);
    EXPECT_NEAR(d.translation, 0.005, 1e-9);
    EXPECT_NEAR(d.rotation, 0.5 * M_PI / 180.0, 1e-9);
    EXPECT_APPROX(reportedPose(truth, error, view), reported) << "deterministic";
  }
  EXPECT_NOT_APPROX(reportedPose(truth, error, 0), reportedPose(truth, error, 1));
  EXPECT_APPROX(reportedPose(truth, FkError{}, 0), truth);
}

}  // namespace
}  // namespace pomeseg::sim
