#include "engine/simrig/simulated_camera.h"

#include "engine/core/random.h"

namespace pomeseg::simrig {

SimulatedCamera::SimulatedCamera(std::shared_ptr<const sim::Sr300Simulator> sensor,
                                 std::shared_ptr<const sim::SimulatedArm> arm, robot::CameraMount mount,
                                 sim::FkError fkError, std::uint64_t seed, sim::Miscalibration calibration)
    : sensor_(std::move(sensor)),
      joints_([arm] { return arm->joints(); }),
      time_([arm] { return arm->time(); }),
      model_(arm->model()),
      mount_(mount),
      fkError_(fkError),
      calibration_(calibration),
      seed_(seed) {}

SimulatedCamera::SimulatedCamera(std::shared_ptr<const sim::Sr300Simulator> sensor,
                                 std::function<robot::JointVector()> joints, robot::SawyerModel model,
                                 robot::CameraMount mount, sim::FkError fkError, std::uint64_t seed,
                                 sim::Miscalibration calibration)
    : sensor_(std::move(sensor)),
      joints_(std::move(joints)),
      time_([] { return 0.0; }),
      model_(std::move(model)),
      mount_(mount),
      fkError_(fkError),
      calibration_(calibration),
      seed_(seed) {}

std::optional<core::RgbdFrame> SimulatedCamera::grab(const std::stop_token& stop) {
  if (stop.stop_requested()) {
    return std::nullopt;
  }
  core::RgbdFrame frame;
  frame.index = next_;
  const robot::JointVector q = joints_();
  frame.stamp = time_();
  const sim::CameraPoses poses = sim::cameraPoses(model_, q, mount_, fkError_, calibration_, next_);
  const core::Pose& truth = poses.truth;
  sim::RenderedFrame rendered =
      sensor_->render(truth, core::mix64(seed_ ^ (0x5A17ULL + static_cast<std::uint64_t>(next_))));
  frame.color = std::move(rendered.color);
  frame.depth = std::move(rendered.depth);
  frame.labels = std::move(rendered.labels);
  frame.intrinsics = sensor_->intrinsics();
  frame.truePose = truth;
  frame.reportedPose = poses.reported;
  frame.joints = robot::jointsToArray(q);
  ++next_;
  return frame;
}

std::string SimulatedCamera::describe() const {
  return "simulated SR300 on the simulated Sawyer ('" + sensor_->scene()->name + "')";
}

}  // namespace pomeseg::simrig
