/// @brief RosCamera: RGB-D frames from ROS topics (realsense2_camera's colour, aligned depth and CameraInfo) as a
/// CameraSource.
#pragma once

#include "engine/devices/camera_source.h"
#include "engine/robot/kinematics.h"

#include <memory>
#include <string>

namespace pomeseg::rosbridge {

struct RosCameraOptions {
  std::string colorTopic = "/camera/color/image_raw";
  std::string depthTopic = "/camera/aligned_depth_to_color/image_raw";
  std::string infoTopic = "/camera/color/camera_info";
  double depthUnits =
      0.001;  ///< m per raw unit of 16UC1 depth (realsense2_camera: mm; the SR300's raw unit is 0.000124986647)
  double syncTolerance = 0.02;                           ///< s between the colour and depth stamps of a frame
  double timeout = 5.0;                                  ///< s to wait for CameraInfo and for each frame
  std::string jointStatesTopic = "/robot/joint_states";  ///< the arm's joints give each frame's pose ("" : none)
  double jointMaxAge = 0.2;                              ///< s: older joint states are not used for a pose
  robot::CameraMount mount;
};

/// Depth is expected aligned to the colour image (realsense2_camera with align_depth), in the
/// colour camera's intrinsics (CameraInfo of the colour topic). Construction connects and waits
/// for CameraInfo; frames are the newest colour/depth pair within the tolerance.
///
/// Threading: as CameraSource (one thread); ROS callbacks run on ROS's spinner threads.
class RosCamera final : public devices::CameraSource {
 public:
  /// Throws core::InputError: master unreachable, no CameraInfo within the timeout.
  explicit RosCamera(RosCameraOptions options = {});
  ~RosCamera() override;
  RosCamera(const RosCamera&) = delete;
  RosCamera& operator=(const RosCamera&) = delete;

  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const override { return intrinsics_; }
  /// Throws core::InputError naming the topic: no images within the timeout, colour and depth out
  /// of sync, an unsupported encoding, a size that is not CameraInfo's.
  [[nodiscard]] std::optional<devices::RgbdFrame> grab(const std::stop_token& stop) override;
  [[nodiscard]] std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  core::CameraIntrinsics intrinsics_;
};

}  // namespace pomeseg::rosbridge
