/// @brief SimulatedCamera: the simulated SR300 on the simulated Sawyer, as a CameraSource.
#pragma once

#include "engine/devices/camera_source.h"
#include "engine/robot/kinematics.h"
#include "engine/sim/simulated_arm.h"
#include "engine/sim/sr300_simulator.h"

#include <functional>
#include <memory>

namespace pomeseg::simrig {

/// Each grab() renders the scene from where the arm's camera is now; the reported pose carries
/// the configured FK error. Never runs out.
///
/// Threading: as devices::CameraSource; the arm may move concurrently (its joints are read once per grab).
class SimulatedCamera final : public devices::CameraSource {
 public:
  SimulatedCamera(std::shared_ptr<const sim::Sr300Simulator> sensor, std::shared_ptr<const sim::SimulatedArm> arm,
                  robot::CameraMount mount = {}, sim::FkError fkError = {}, std::uint64_t seed = 1,
                  sim::Miscalibration calibration = sim::Miscalibration::none());
  /// Where the joints come from when the arm is elsewhere (e.g. behind pomeseg-armd): `joints`
  /// is called once per grab and may throw core::InputError (lost connection).
  SimulatedCamera(std::shared_ptr<const sim::Sr300Simulator> sensor, std::function<robot::JointVector()> joints,
                  robot::SawyerModel model = {}, robot::CameraMount mount = {}, sim::FkError fkError = {},
                  std::uint64_t seed = 1, sim::Miscalibration calibration = sim::Miscalibration::none());

  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const override { return sensor_->intrinsics(); }
  [[nodiscard]] std::optional<core::RgbdFrame> grab(const std::stop_token& stop) override;
  [[nodiscard]] std::string describe() const override;

 private:
  std::shared_ptr<const sim::Sr300Simulator> sensor_;
  std::function<robot::JointVector()> joints_;
  std::function<double()> time_;
  robot::SawyerModel model_;
  robot::CameraMount mount_;
  sim::FkError fkError_;
  sim::Miscalibration calibration_;
  std::uint64_t seed_;
  int next_ = 0;
};

}  // namespace pomeseg::simrig
