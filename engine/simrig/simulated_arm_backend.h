/// @brief SimulatedArmBackend: the simulated Sawyer (with the Intera action server's semantics) behind
/// devices::ArmBackend.
#pragma once

#include "engine/devices/arm_backend.h"
#include "engine/sim/simulated_arm.h"
#include "engine/simrig/contact_check.h"

#include <memory>

namespace pomeseg::simrig {

/// The simulated Sawyer with the JTAS's semantics. `realTimeFactor` 0 runs as fast as possible,
/// 1 paces the motion in real time.
///
/// Threading: as devices::ArmBackend (the simulated arm serialises its own state).
class SimulatedArmBackend final : public devices::ArmBackend {
 public:
  /// `contacts`, when given, checks every executed trajectory against the true scene.
  explicit SimulatedArmBackend(std::shared_ptr<sim::SimulatedArm> arm, double realTimeFactor = 0.0,
                               std::shared_ptr<ContactCheck> contacts = nullptr)
      : arm_(std::move(arm)), realTimeFactor_(realTimeFactor), contacts_(std::move(contacts)) {}
  [[nodiscard]] const robot::SawyerModel& model() const override { return arm_->model(); }
  [[nodiscard]] robot::JointVector joints() const override { return arm_->joints(); }
  [[nodiscard]] std::optional<std::string> validate(const robot::JointTrajectory& trajectory) const override {
    if (const auto problem = arm_->validate(trajectory)) {
      return std::string(robot::executionCodeName(problem->first)) + ": " + problem->second;
    }
    return std::nullopt;
  }
  [[nodiscard]] robot::ExecutionResult execute(const robot::JointTrajectory& trajectory,
                                               const std::stop_token& stop) override {
    if (contacts_) {
      contacts_->check(trajectory);
    }
    return arm_->execute(trajectory, stop, {}, realTimeFactor_);
  }
  [[nodiscard]] std::string describe() const override { return "simulated Sawyer"; }
  [[nodiscard]] const std::shared_ptr<sim::SimulatedArm>& arm() const { return arm_; }

 private:
  std::shared_ptr<sim::SimulatedArm> arm_;
  double realTimeFactor_;
  std::shared_ptr<ContactCheck> contacts_;
};

}  // namespace pomeseg::simrig
