#include "engine/rosbridge/trajectory_data.h"

#include <cmath>
#include <optional>

namespace pomeseg::rosbridge {
namespace {

// control_msgs/FollowJointTrajectoryResult's constants.
constexpr int kSuccessful = 0;
constexpr int kInvalidGoal = -1;
constexpr int kInvalidJoints = -2;
constexpr int kPathToleranceViolated = -4;
constexpr int kGoalToleranceViolated = -5;

std::vector<double> values(const robot::JointVector& v) {
  return {v.data(), v.data() + v.size()};
}

std::optional<robot::JointVector> vectorOf(const std::vector<double>& v) {
  if (v.size() != static_cast<std::size_t>(robot::kJoints)) {
    return std::nullopt;
  }
  return robot::JointVector(Eigen::Map<const robot::JointVector>(v.data()));
}

}  // namespace

TrajectoryData trajectoryData(const robot::JointTrajectory& t) {
  TrajectoryData d;
  d.jointNames = t.jointNames;
  for (const auto& p : t.points) {
    d.points.push_back({values(p.positions), p.velocities ? values(*p.velocities) : std::vector<double>{},
                        p.accelerations ? values(*p.accelerations) : std::vector<double>{}, p.time});
  }
  return d;
}

robot::JointTrajectory jointTrajectory(const TrajectoryData& data) {
  robot::JointTrajectory t;
  t.jointNames = data.jointNames;
  for (const auto& p : data.points) {
    robot::TrajectoryPoint point;
    point.positions = vectorOf(p.positions).value_or(robot::JointVector::Constant(std::nan("")));
    point.velocities = vectorOf(p.velocities);
    point.accelerations = vectorOf(p.accelerations);
    point.time = p.time;
    t.points.push_back(point);
  }
  return t;
}

int errorCodeOf(robot::ExecutionCode code) {
  switch (code) {
    case robot::ExecutionCode::InvalidJoints:
      return kInvalidJoints;
    case robot::ExecutionCode::InvalidGoal:
      return kInvalidGoal;
    case robot::ExecutionCode::PathToleranceViolated:
      return kPathToleranceViolated;
    case robot::ExecutionCode::GoalToleranceViolated:
      return kGoalToleranceViolated;
    case robot::ExecutionCode::ConnectionLost:
      return kInvalidGoal;
    case robot::ExecutionCode::Succeeded:
    case robot::ExecutionCode::Preempted:
      break;
  }
  return kSuccessful;
}

robot::ExecutionCode executionCodeOf(int errorCode) {
  switch (errorCode) {
    case kInvalidJoints:
      return robot::ExecutionCode::InvalidJoints;
    case kPathToleranceViolated:
      return robot::ExecutionCode::PathToleranceViolated;
    case kGoalToleranceViolated:
      return robot::ExecutionCode::GoalToleranceViolated;
    default:
      return robot::ExecutionCode::InvalidGoal;
  }
}

}  // namespace pomeseg::rosbridge
