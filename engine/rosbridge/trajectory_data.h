/// @brief pomeseg's joint trajectories and execution codes ↔ the plain TrajectoryData and control_msgs error codes.
#pragma once

#include "engine/robot/joint_trajectory.h"
#include "engine/robot/trajectory_execution.h"
#include "engine/rosbridge/ros_client.h"

namespace pomeseg::rosbridge {

/// Positions, velocities and accelerations (when known) and times of every point.
[[nodiscard]] TrajectoryData trajectoryData(const robot::JointTrajectory& trajectory);
/// The reverse; a point whose positions are not 7 values gets NaN positions (validation rejects it),
/// velocities / accelerations that are not 7 values are unknown.
[[nodiscard]] robot::JointTrajectory jointTrajectory(const TrajectoryData& data);

/// control_msgs/FollowJointTrajectoryResult error_code of an outcome (SUCCESSFUL 0 for success
/// and preemption, which is a goal state, not an error code) and back (unknown codes: INVALID_GOAL).
[[nodiscard]] int errorCodeOf(robot::ExecutionCode code);
[[nodiscard]] robot::ExecutionCode executionCodeOf(int errorCode);

}  // namespace pomeseg::rosbridge
