#include "engine/robot/trajectory_execution.h"

namespace pomeseg::robot {

const char* executionCodeName(ExecutionCode code) {
  switch (code) {
    case ExecutionCode::Succeeded:
      return "succeeded";
    case ExecutionCode::InvalidJoints:
      return "invalid_joints";
    case ExecutionCode::InvalidGoal:
      return "invalid_goal";
    case ExecutionCode::PathToleranceViolated:
      return "path_tolerance_violated";
    case ExecutionCode::GoalToleranceViolated:
      return "goal_tolerance_violated";
    case ExecutionCode::Preempted:
      return "preempted";
    case ExecutionCode::ConnectionLost:
      return "connection_lost";
  }
  return "invalid_goal";
}

}  // namespace pomeseg::robot
