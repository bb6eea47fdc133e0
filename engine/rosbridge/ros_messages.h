/// @brief sensor_msgs Image / CameraInfo ↔ the plain RosImage / RosCameraInfo (C++17 only: for the ROS-facing sources).
#pragma once

#include "engine/rosbridge/ros_client.h"

#include <cstdint>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <string>
#include <vector>

namespace pomeseg::rosbridge {

/// `stamp` is the header's (s). For messages of any allocator (a subscriber's, or a bag's bounded one).
template <class Allocator>
[[nodiscard]] RosImage imageOf(const std::string& topic, const sensor_msgs::Image_<Allocator>& m) {
  return {topic,
          m.header.stamp.toSec(),
          static_cast<int>(m.width),
          static_cast<int>(m.height),
          std::string(m.encoding.begin(), m.encoding.end()),
          m.step,
          m.is_bigendian != 0,
          std::vector<std::uint8_t>(m.data.begin(), m.data.end()),
          std::string(m.header.frame_id.begin(), m.header.frame_id.end())};
}

template <class Allocator>
[[nodiscard]] RosCameraInfo cameraInfoOf(const std::string& topic, const sensor_msgs::CameraInfo_<Allocator>& m) {
  RosCameraInfo info;
  info.topic = topic;
  info.width = static_cast<int>(m.width);
  info.height = static_cast<int>(m.height);
  for (std::size_t i = 0; i < 9; ++i) {
    info.k[i] = m.K[i];
  }
  info.distortionModel.assign(m.distortion_model.begin(), m.distortion_model.end());
  info.distortion.assign(m.D.begin(), m.D.end());
  return info;
}

/// Messages in the colour camera's optical frame, stamped `stamp` (s; 0: now).
[[nodiscard]] sensor_msgs::Image imageMessage(const RosImage& image);
[[nodiscard]] sensor_msgs::CameraInfo cameraInfoMessage(const RosCameraInfo& info, double stamp);

}  // namespace pomeseg::rosbridge
