#include "engine/planning/time_parameterization.h"

#include "engine/core/error.h"
#include "engine/sim/simulated_arm.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

#include <random>

namespace pomeseg::planning {
namespace {

const robot::JointVector kNeutral = *robot::SawyerModel::namedPose("neutral");

std::vector<robot::JointVector> randomPath(std::uint64_t seed, int points) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> step(-0.35, 0.35);
  std::vector<robot::JointVector> path{kNeutral};
  for (int i = 1; i < points; ++i) {
    robot::JointVector q = path.back();
    for (int j = 0; j < robot::kJoints; ++j) {
      q[j] += step(rng);
    }
    path.push_back(q);
  }
  return path;
}

TEST(TimeParameterization, RespectsTheLimitsAndStartsAndEndsAtRest) {
  const robot::SawyerModel model;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto path = randomPath(seed, 8);
    TimeParameterizationOptions options;
    options.velocityScale = 0.5;
    options.accelerationScale = 0.5;
    const robot::JointTrajectory t = timeParameterize(model, path, options);
    ASSERT_GE(t.points.size(), 3U);
    EXPECT_DOUBLE_EQ(t.points.front().time, 0.0);
    EXPECT_APPROX(t.points.front().positions, path.front());
    EXPECT_APPROX(t.points.back().positions, path.back());
    EXPECT_TRUE(t.points.front().velocities->isZero());
    EXPECT_TRUE(t.points.back().velocities->isZero());
    for (std::size_t i = 1; i < t.points.size(); ++i) {
      EXPECT_GT(t.points[i].time, t.points[i - 1].time);
      EXPECT_LE(t.points[i].time - t.points[i - 1].time, options.sampleDt + 1e-9);
    }
    const LimitUsage usage = limitUsage(model, t);
    EXPECT_LE(usage.velocity, 0.5 * 1.01) << "seed " << seed;
    // Blend boundaries switch curvature within one integration step: a small overshoot.
    EXPECT_LE(usage.acceleration, 0.5 * 1.25) << "seed " << seed;
    EXPECT_GT(usage.velocity, 0.3) << "time-optimal: some joint runs near its limit";
  }
}

TEST(TimeParameterization, StaysWithinTheBlendDeviationOfTheWaypoints) {
  const robot::SawyerModel model;
  const auto path = randomPath(9, 6);
  TimeParameterizationOptions options;
  options.maxDeviation = 0.02;
  options.sampleDt = 0.01;
  const robot::JointTrajectory t = timeParameterize(model, path, options);
  // Every sample lies within the deviation (plus one sample's travel) of the polyline.
  for (const auto& p : t.points) {
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const robot::JointVector ab = path[i + 1] - path[i];
      const double s = std::clamp((p.positions - path[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p.positions - (path[i] + s * ab)).norm());
    }
    EXPECT_LT(best, 0.025);
  }
}

TEST(TimeParameterization, IsFasterThanTheQuinticStraightLineAtTheSameLimits) {
  const robot::SawyerModel model;
  robot::JointVector goal = kNeutral;
  goal[0] += 1.0;
  goal[3] -= 0.6;
  TimeParameterizationOptions options;
  options.velocityScale = 0.5;
  options.accelerationScale = 0.5;
  const double optimal = timeParameterize(model, {kNeutral, goal}, options).duration();
  const double quintic = robot::straightLineTrajectory(model, kNeutral, goal, 0.5).duration();
  EXPECT_LT(optimal, quintic);
  EXPECT_GT(optimal, 0.3 * quintic);
}

TEST(TimeParameterization, TheSimulatedJointTrajectoryServerAcceptsAndTracksIt) {
  const robot::SawyerModel model;
  sim::SimulatedArm arm(model);
  const auto path = randomPath(3, 6);
  const robot::JointTrajectory t = timeParameterize(model, path);
  EXPECT_FALSE(arm.validate(t).has_value());
  const robot::ExecutionResult r = arm.execute(t);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((arm.joints() - path.back()).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(r.maxPathError, 0.1);
}

TEST(TimeParameterization, DegenerateAndBadPaths) {
  const robot::SawyerModel model;
  EXPECT_THROW((void)timeParameterize(model, {}), core::InputError);
  robot::JointVector bad = kNeutral;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)timeParameterize(model, {kNeutral, bad}), core::InputError);
  const robot::JointTrajectory still = timeParameterize(model, {kNeutral, kNeutral});
  ASSERT_EQ(still.points.size(), 1U);
  EXPECT_DOUBLE_EQ(still.duration(), 0.0);
}

}  // namespace
}  // namespace pomeseg::planning
