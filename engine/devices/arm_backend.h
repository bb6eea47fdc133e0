/// @brief ArmBackend: the joint-level arm a motion service drives (the simulated Sawyer; real hardware plugs in here).
#pragma once

#include "engine/robot/joint_trajectory.h"
#include "engine/robot/sawyer.h"
#include "engine/sim/simulated_arm.h"

#include <memory>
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
  [[nodiscard]] virtual sim::ExecutionResult execute(const robot::JointTrajectory& trajectory,
                                                     const std::stop_token& stop) = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// The simulated Sawyer with the JTAS's semantics. `realTimeFactor` 0 runs as fast as possible,
/// 1 paces the motion in real time.
class SimulatedArmBackend final : public ArmBackend {
 public:
  explicit SimulatedArmBackend(std::shared_ptr<sim::SimulatedArm> arm, double realTimeFactor = 0.0)
      : arm_(std::move(arm)), realTimeFactor_(realTimeFactor) {}
  [[nodiscard]] const robot::SawyerModel& model() const override { return arm_->model(); }
  [[nodiscard]] robot::JointVector joints() const override { return arm_->joints(); }
  [[nodiscard]] std::optional<std::string> validate(const robot::JointTrajectory& trajectory) const override {
    if (const auto problem = arm_->validate(trajectory)) {
      return std::string(sim::executionCodeName(problem->first)) + ": " + problem->second;
    }
    return std::nullopt;
  }
  [[nodiscard]] sim::ExecutionResult execute(const robot::JointTrajectory& trajectory,
                                             const std::stop_token& stop) override {
    return arm_->execute(trajectory, stop, {}, realTimeFactor_);
  }
  [[nodiscard]] std::string describe() const override { return "simulated Sawyer"; }
  [[nodiscard]] const std::shared_ptr<sim::SimulatedArm>& arm() const { return arm_; }

 private:
  std::shared_ptr<sim::SimulatedArm> arm_;
  double realTimeFactor_;
};

}  // namespace pomeseg::devices
