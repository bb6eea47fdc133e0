/// @brief JointTrajectory: timed joint waypoints as the Intera joint trajectory action server takes them.
#pragma once

#include "engine/robot/sawyer.h"

#include <optional>
#include <string>
#include <vector>

namespace pomeseg::robot {

struct TrajectoryPoint {
  JointVector positions = JointVector::Zero();
  std::optional<JointVector> velocities;
  std::optional<JointVector> accelerations;
  double time = 0.0;  ///< seconds from the trajectory's start (time_from_start)
};

/// Joint names may come in any order (as in trajectory_msgs/JointTrajectory); positions follow them.
struct JointTrajectory {
  std::vector<std::string> jointNames{SawyerModel::jointNames().begin(), SawyerModel::jointNames().end()};
  std::vector<TrajectoryPoint> points;

  [[nodiscard]] double duration() const { return points.empty() ? 0.0 : points.back().time; }
};

/// A straight joint-space move from `from` to `to` with quintic (minimum-jerk) timing, as fast as
/// `speedScale` (0..1] of the velocity and acceleration limits allow, sampled every `sampleDt`
/// seconds (the last sample is exactly at the end). Point 0 is `from` at t = 0, at rest.
[[nodiscard]] JointTrajectory straightLineTrajectory(const SawyerModel& model, const JointVector& from,
                                                     const JointVector& to, double speedScale = 0.5,
                                                     double sampleDt = 0.1);

}  // namespace pomeseg::robot
