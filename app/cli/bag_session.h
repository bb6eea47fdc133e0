/// @brief pomeseg-cli's ROS devices: RealSense .bag recordings as sessions (import-bag, scan --session X.bag) and the
/// ROS camera (scan --camera ros).
#pragma once

#include "engine/devices/camera_source.h"
#include "engine/robot/kinematics.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace pomeseg::cli {

struct BagSessionOptions {
  int every = 1;
  int maxFrames = 0;
  double syncMs = 0.0;  ///< 0: automatic (rosbridge::BagImportOptions::syncTolerance)
  double depthUnits = 0.0;
};

/// Converts `bag` into the session folder `out`; returns the summary (frames, with_pose, topics,
/// depth_units, aligned, unmatched). Throws core::InputError (also when built without ROS).
[[nodiscard]] nlohmann::json importBagSession(const std::filesystem::path& bag, const std::filesystem::path& out,
                                              const BagSessionOptions& options, bool overwrite);

struct RosCameraCliOptions {
  std::string colorTopic = "/camera/color/image_raw";
  std::string depthTopic = "/camera/aligned_depth_to_color/image_raw";
  std::string infoTopic = "/camera/color/camera_info";
  double depthUnits = 0.001;
  double syncMs = 20.0;
  double timeout = 5.0;
  robot::CameraMount mount;  ///< the camera on the hand (--mount), for the frames' reported poses
};

/// The RGB-D camera on ROS topics (poses from /robot/joint_states). Throws core::InputError
/// (no master, no CameraInfo; also when built without ROS).
[[nodiscard]] std::unique_ptr<devices::CameraSource> makeRosCamera(const RosCameraCliOptions& options);

}  // namespace pomeseg::cli
