/// @brief RosArmBackend: the real Sawyer through the Intera SDK — joint states in, FollowJointTrajectory goals out.
#pragma once

#include "engine/devices/arm_backend.h"

#include <memory>
#include <string>

namespace pomeseg::rosbridge {

struct RosArmOptions {
  std::string jointStatesTopic = "/robot/joint_states";
  std::string actionName = "/robot/limb/right/follow_joint_trajectory";
  double connectTimeout = 5.0;  ///< s: for the master, the first joint state and the action server
  double resultMargin = 10.0;   ///< s beyond a trajectory's duration before the goal counts as lost
  double stateMaxAge = 1.0;     ///< s: older joint states mean the robot stopped publishing
  double startTolerance = 0.2;  ///< rad: point 0 must be this close to the arm (the JTAS aborts beyond)
};

/// A Sawyer driven through ROS 1. Construction connects (master, first joint state on the
/// topic, action server) and throws core::InputError naming what is missing within
/// `connectTimeout`. execute() sends the trajectory as a goal (point 0 at the arm's joints at
/// t = 0, last point at rest), follows feedback, waits for the result; a stop request cancels
/// the goal. Every result code becomes a failure with its name and the controller's text.
///
/// Threading: joints() and describe() from any thread (the joint state is updated on ROS's
/// spinner threads); execute() from one thread at a time.
class RosArmBackend final : public devices::ArmBackend {
 public:
  explicit RosArmBackend(RosArmOptions options = {}, robot::SawyerModel model = {});
  ~RosArmBackend() override;
  RosArmBackend(const RosArmBackend&) = delete;
  RosArmBackend& operator=(const RosArmBackend&) = delete;

  [[nodiscard]] const robot::SawyerModel& model() const override;
  /// The latest joint state; throws core::InputError when none arrived for stateMaxAge.
  [[nodiscard]] robot::JointVector joints() const override;
  [[nodiscard]] std::optional<std::string> validate(const robot::JointTrajectory& trajectory) const override;
  [[nodiscard]] robot::ExecutionResult execute(const robot::JointTrajectory& trajectory,
                                               const std::stop_token& stop) override;
  [[nodiscard]] std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pomeseg::rosbridge
