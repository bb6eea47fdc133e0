/// @brief RealSense .bag recordings (ROS 1 bags): read message by message and write, behind plain C++17 types.
#pragma once

#include "engine/rosbridge/ros_client.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pomeseg::rosbridge {

using BagImage = RosImage;
using BagCameraInfo = RosCameraInfo;

struct BagJointState {
  std::string topic;
  double stamp = 0.0;
  std::vector<std::string> names;
  std::vector<double> positions;
};

struct BagTransform {
  std::string topic;
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{0.0, 0.0, 0.0, 1.0};  ///< x, y, z, w
};

/// One transform of a tf2_msgs/TFMessage (`/tf_static` of a realsense2_camera record): the pose of `child` in
/// `parent` (p_parent = T · p_child).
struct BagTfTransform {
  std::string topic;
  std::string parent;
  std::string child;
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{0.0, 0.0, 0.0, 1.0};  ///< x, y, z, w
};

struct BagValue {
  std::string topic;
  double value = 0.0;
};

/// What to do with each message of a bag (any callback may be empty). Types other than sensor_msgs/Image, CameraInfo,
/// JointState, geometry_msgs/Transform, tf2_msgs/TFMessage (and tf/tfMessage) and std_msgs/Float32 / Float64 are
/// skipped.
struct BagVisitor {
  std::function<void(const BagImage&)> image;
  std::function<void(const BagCameraInfo&)> cameraInfo;
  std::function<void(const BagJointState&)> jointState;
  std::function<void(const BagTransform&)> transform;
  std::function<void(const BagTfTransform&)> tf;
  std::function<void(const BagValue&)> value;
};

/// Reads `path` through `visitor`, in the file's order (chunks as written: time order for
/// recorders). Its own reader of the bag 2.0 format (Debian 12's rosbag_storage headers do not
/// build: they need ROS 2's pluginlib), with uncompressed, LZ4 and BZ2 chunks, and roscpp's
/// deserialisation with each connection's MD5 sum checked. Throws RosError naming the file when
/// it is missing, not a ROS 1 bag (v2.0), truncated, or has a malformed record or message.
void readBag(const std::string& path, const BagVisitor& visitor);

}  // namespace pomeseg::rosbridge
