// Compiled as C++17 (ROS 1's generated messages).
#include "engine/rosbridge/ros_messages.h"

namespace pomeseg::rosbridge {
namespace {

constexpr const char* kOpticalFrame = "camera_color_optical_frame";

ros::Time timeOf(double stamp) {
  return stamp > 0.0 ? ros::Time(stamp) : ros::Time::now();
}

}  // namespace

sensor_msgs::Image imageMessage(const RosImage& image) {
  sensor_msgs::Image m;
  m.header.stamp = timeOf(image.stamp);
  m.header.frame_id = kOpticalFrame;
  m.width = static_cast<std::uint32_t>(image.width);
  m.height = static_cast<std::uint32_t>(image.height);
  m.encoding = image.encoding;
  m.step = image.step;
  m.is_bigendian = image.bigEndian ? 1 : 0;
  m.data = image.data;
  return m;
}

sensor_msgs::CameraInfo cameraInfoMessage(const RosCameraInfo& info, double stamp) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = timeOf(stamp);
  m.header.frame_id = kOpticalFrame;
  m.width = static_cast<std::uint32_t>(info.width);
  m.height = static_cast<std::uint32_t>(info.height);
  for (std::size_t i = 0; i < 9; ++i) {
    m.K[i] = info.k[i];
  }
  m.distortion_model = info.distortionModel;
  m.D = info.distortion;
  return m;
}

}  // namespace pomeseg::rosbridge
