/// @brief timeParameterize: time-optimal timing of a joint path within velocity and acceleration limits (phase-plane
/// integration, as MoveIt's TOTG).
#pragma once

#include "engine/robot/joint_trajectory.h"
#include "engine/robot/sawyer.h"

#include <vector>

namespace pomeseg::planning {

struct TimeParameterizationOptions {
  double velocityScale = 0.5;      ///< of the Sawyer's joint velocity limits
  double accelerationScale = 0.5;  ///< of its acceleration limits
  double maxDeviation = 0.02;      ///< rad: corners are replaced by circular blends at most this far from the waypoint
  double sampleDt = 0.05;          ///< s between the trajectory points sent to the joint trajectory server
  double pathStep = 0.002;         ///< rad of path length between phase-plane integration points
};

/// Straight segments between the waypoints joined by circular blends (Kunz & Stilman 2012), then
/// the fastest ṡ(s) under the velocity limit curve and the acceleration bounds by a forward and
/// a backward integration pass, then sampling every `sampleDt` (and at the end) with positions,
/// velocities and accelerations. Point 0 is the first waypoint at t = 0, at rest; the last point
/// is the last waypoint, at rest. Throws core::InputError for an empty or non-finite path.
///
/// Threading: pure function.
[[nodiscard]] robot::JointTrajectory timeParameterize(const robot::SawyerModel& model,
                                                      const std::vector<robot::JointVector>& path,
                                                      const TimeParameterizationOptions& options = {});

/// Largest |velocity| / limit and |acceleration| / limit over a trajectory's points (for tests and reports).
struct LimitUsage {
  double velocity = 0.0;
  double acceleration = 0.0;
};
[[nodiscard]] LimitUsage limitUsage(const robot::SawyerModel& model, const robot::JointTrajectory& trajectory);

}  // namespace pomeseg::planning
