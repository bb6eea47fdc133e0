/// @brief sensor_msgs Image / CameraInfo ↔ the plain RosImage / RosCameraInfo (C++17 only: for the ROS-facing sources).
#pragma once

#include "engine/rosbridge/ros_client.h"

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <string>

namespace pomeseg::rosbridge {

/// `stamp` is the header's (s).
[[nodiscard]] RosImage imageOf(const std::string& topic, const sensor_msgs::Image& message);
[[nodiscard]] RosCameraInfo cameraInfoOf(const std::string& topic, const sensor_msgs::CameraInfo& message);

/// Messages in the colour camera's optical frame, stamped `stamp` (s; 0: now).
[[nodiscard]] sensor_msgs::Image imageMessage(const RosImage& image);
[[nodiscard]] sensor_msgs::CameraInfo cameraInfoMessage(const RosCameraInfo& info, double stamp);

}  // namespace pomeseg::rosbridge
