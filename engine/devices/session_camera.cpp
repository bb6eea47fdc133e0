#include "engine/devices/session_camera.h"

namespace pomeseg::devices {

SessionCamera::SessionCamera(const std::filesystem::path& directory) : reader_(directory) {}

std::optional<RgbdFrame> SessionCamera::grab(const std::stop_token& stop) {
  if (stop.stop_requested() || next_ >= reader_.size()) {
    return std::nullopt;
  }
  const session::Frame f = reader_.readFrame(next_);
  RgbdFrame frame;
  frame.index = f.info.index;
  frame.stamp = f.info.stamp;
  frame.color = f.color;
  frame.depth = f.depth;
  frame.intrinsics = reader_.camera();
  frame.labels = f.labels;
  frame.reportedPose = f.reportedPose;
  frame.joints = f.info.joints;
  if (const auto& truth = reader_.groundTruth(); truth && next_ < truth->truePoses.size()) {
    frame.truePose = truth->truePoses[next_];
  }
  ++next_;
  return frame;
}

std::string SessionCamera::describe() const {
  return "session " + reader_.directory().string() + " (" + std::to_string(reader_.size()) + " frames)";
}

}  // namespace pomeseg::devices
