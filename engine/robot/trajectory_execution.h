/// @brief ExecutionResult: how an arm's execution of a joint trajectory ended (any arm: simulated, ROS, armd).
#pragma once

#include "engine/robot/sawyer.h"

#include <string>

namespace pomeseg::robot {

/// The outcomes of the Intera joint trajectory action server (control_msgs/FollowJointTrajectory), which every arm
/// backend reports in: the simulated Sawyer, the real one through ROS, and pomeseg-armd's replies.
enum class ExecutionCode {
  Succeeded,
  InvalidJoints,
  InvalidGoal,
  PathToleranceViolated,
  GoalToleranceViolated,
  Preempted,
  ConnectionLost  ///< the controller (or what connects to it) went away mid-motion
};

/// "succeeded", "invalid_joints", "invalid_goal", "path_tolerance_violated", "goal_tolerance_violated", "preempted",
/// "connection_lost".
[[nodiscard]] const char* executionCodeName(ExecutionCode code);

struct ExecutionResult {
  ExecutionCode code = ExecutionCode::InvalidGoal;
  std::string reason;         ///< empty on success
  double duration = 0.0;      ///< seconds spent moving
  double maxPathError = 0.0;  ///< rad, largest tracking error seen
  JointVector finalJoints = JointVector::Zero();
  [[nodiscard]] bool ok() const { return code == ExecutionCode::Succeeded; }
};

}  // namespace pomeseg::robot
