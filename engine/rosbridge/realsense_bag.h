/// @brief RealSense .bag recordings as pomeseg sessions: pair depth and colour, align depth to colour, poses from joint
/// states.
#pragma once

#include "engine/core/intrinsics.h"
#include "engine/robot/kinematics.h"

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::rosbridge {

struct BagImportOptions {
  /// s: a depth and a colour image this close form a frame. 0 (the default): automatic — 20 ms, or three quarters of
  /// the slower stream's median frame interval when larger (the RealSense Viewer records its streams unsynchronised:
  /// at 6 fps colour and depth are ~100 ms apart), at most 0.2 s.
  double syncTolerance = 0.0;
  double jointTolerance = 0.05;  ///< s: the joint state nearest a frame, at most this far, gives its pose
  int every = 1;                 ///< keep every n-th frame
  int maxFrames = 0;             ///< 0: all
  double depthUnits =
      0.0;  ///< m per raw unit; 0: the recorded Depth Units option, else the SR300's (or mm for ROS topics)
  robot::CameraMount mount;  ///< hand to camera, for poses from joints
};

struct BagImportSummary {
  std::size_t frames = 0;  ///< written to the session
  std::size_t depthImages = 0;
  std::size_t colorImages = 0;
  std::size_t unmatched = 0;  ///< depth images with no colour image within syncTolerance
  std::size_t withPose = 0;   ///< frames with a pose from the arm's joint states
  double depthUnits = 0.0;
  std::string depthTopic;
  std::string colorTopic;
  bool aligned = false;        ///< depth was already aligned to colour (otherwise reprojected here)
  double syncTolerance = 0.0;  ///< s, the one used
  core::CameraIntrinsics camera;
  std::vector<std::string> warnings;  ///< e.g. unaligned depth without extrinsics (identity assumed)
  std::string extrinsicsFrom;         ///< where depth → colour came from ("" when none was needed or found)
};

/// Converts a recording into a session folder (session.json, PNGs, poses.txt) that plays back
/// like a simulated one. Layouts: RealSense Viewer / librealsense (`/device_0/sensor_<i>/<Stream>_<j>/
/// image/data`, `.../info/camera_info`, `.../tf/<k>` extrinsics, `/device_0/sensor_<i>/option/
/// Depth_Units/value`) and `rosbag record` of realsense2_camera (`/camera/color/image_raw`,
/// `/camera/aligned_depth_to_color/image_raw`, `.../camera_info`). Depth 16UC1 / mono16 (raw units)
/// or 32FC1 (metres); colour rgb8, bgr8, rgba8, bgra8. Poses come from sensor_msgs/JointState
/// messages with right_j0..right_j6 (forward kinematics and `mount`); without them the frames are
/// a single-view sequence (no poses). Extrinsics follow librealsense: a stream's `tf` maps the reference stream's
/// coordinates into the stream's (p_colour = R·p_depth + t). Raw depth 65535 (no data, on some firmware) is invalid.
/// Throws core::InputError naming the file and the problem:
/// unreadable / truncated bag, no depth or colour stream, a stream without CameraInfo, an
/// unsupported encoding, image sizes that disagree with their CameraInfo, no depth/colour pair in
/// sync.
BagImportSummary importRealSenseBag(const std::filesystem::path& bag, const std::filesystem::path& session,
                                    const BagImportOptions& options = {}, bool overwrite = false);

}  // namespace pomeseg::rosbridge
