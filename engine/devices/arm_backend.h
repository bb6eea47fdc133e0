/// @brief ArmBackend: the joint-level arm a motion service drives (a real Sawyer through ROS, or the simulated one).
#pragma once

#include "engine/robot/joint_trajectory.h"
#include "engine/robot/sawyer.h"
#include "engine/robot/trajectory_execution.h"

#include <optional>
#include <stop_token>
#include <string>

namespace pomeseg::devices {

/// Threading: joints() and describe() from any thread; execute() from one thread at a time.
class ArmBackend {
 public:
  virtual ~ArmBackend() = default;
  [[nodiscard]] virtual const robot::SawyerModel& model() const = 0;
  [[nodiscard]] virtual robot::JointVector joints() const = 0;
  /// Why the trajectory would be rejected before moving, or nullopt.
  [[nodiscard]] virtual std::optional<std::string> validate(const robot::JointTrajectory& trajectory) const = 0;
  /// Executes to the end, a stop request (decelerate, then "preempted") or a failure.
  [[nodiscard]] virtual robot::ExecutionResult execute(const robot::JointTrajectory& trajectory,
                                                       const std::stop_token& stop) = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace pomeseg::devices
