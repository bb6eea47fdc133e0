#include "engine/rosbridge/ros_camera.h"

#include "engine/core/error.h"
#include "engine/rosbridge/image_messages.h"
#include "engine/rosbridge/ros_client.h"

#include <cmath>

namespace pomeseg::rosbridge {

struct RosCamera::Impl {
  RosCameraOptions options;
  std::unique_ptr<ImageStreams> streams;
  std::unique_ptr<JointStateListener> joints;
  int frames = 0;
  double firstStamp = -1.0;
};

RosCamera::RosCamera(RosCameraOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  const RosCameraOptions& o = impl_->options;
  try {
    connectToRos("pomeseg_camera", o.timeout);
  } catch (const RosError& e) {
    throw core::InputError("ros camera", e.what());
  }
  impl_->streams = std::make_unique<ImageStreams>(ImageTopics{o.colorTopic, o.depthTopic, o.infoTopic});
  if (!o.jointStatesTopic.empty()) {
    const auto& names = robot::SawyerModel::jointNames();
    impl_->joints =
        std::make_unique<JointStateListener>(o.jointStatesTopic, std::vector<std::string>(names.begin(), names.end()));
  }
  RosCameraInfo info;
  if (!impl_->streams->cameraInfo(o.timeout, info)) {
    throw core::InputError(o.infoTopic, "no CameraInfo within " + formatNumber(o.timeout) +
                                            " s (is the camera node running? the intrinsics come from it)");
  }
  intrinsics_ = intrinsicsOf(info);
  intrinsics_.depthScale = 0.000124986647;  // the frames' raw unit: the SR300's, whatever the topic's
  intrinsics_.distortionModel =
      info.distortionModel == "plumb_bob" || info.distortionModel.empty() ? std::string() : info.distortionModel;
  if (const auto problem = intrinsics_.problem()) {
    throw core::InputError(o.infoTopic, "unusable CameraInfo: " + *problem);
  }
}

RosCamera::~RosCamera() = default;

std::optional<devices::RgbdFrame> RosCamera::grab(const std::stop_token& stop) {
  const RosCameraOptions& o = impl_->options;
  RosImage color;
  RosImage depth;
  double gap = 0.0;
  // Only frames taken after this call: the scan grabs once the arm has stopped.
  const auto result = impl_->streams->next(
      o.timeout, o.syncTolerance, rosNow(), [&stop] { return stop.stop_requested(); }, color, depth, gap);
  switch (result) {
    case ImageStreams::Pair::Stopped:
      return std::nullopt;
    case ImageStreams::Pair::NoColor:
      throw core::InputError(o.colorTopic, "no colour image within " + formatNumber(o.timeout) + " s");
    case ImageStreams::Pair::NoDepth:
      throw core::InputError(o.depthTopic, "no depth image within " + formatNumber(o.timeout) + " s");
    case ImageStreams::Pair::OutOfSync:
      throw core::InputError(o.depthTopic, "colour and depth are out of sync: the nearest stamps are " +
                                               formatNumber(gap * 1000.0) + " ms apart (tolerance " +
                                               formatNumber(o.syncTolerance * 1000.0) + " ms)");
    case ImageStreams::Pair::Ok:
      break;
  }
  for (const RosImage* image : {&color, &depth}) {
    if (image->width != intrinsics_.width || image->height != intrinsics_.height) {
      throw core::InputError(image->topic, "the image is " + std::to_string(image->width) + " x " +
                                               std::to_string(image->height) + ", CameraInfo says " +
                                               std::to_string(intrinsics_.width) + " x " +
                                               std::to_string(intrinsics_.height) + " (is depth aligned to colour?)");
    }
  }
  devices::RgbdFrame frame;
  frame.index = impl_->frames++;
  if (impl_->firstStamp < 0.0) {
    impl_->firstStamp = depth.stamp;
  }
  frame.stamp = depth.stamp - impl_->firstStamp;
  frame.color = colorImage(color, o.colorTopic);
  frame.intrinsics = intrinsics_;
  const std::vector<double> metres = depthMetres(depth, o.depthUnits, o.depthTopic);
  frame.depth = core::ImageU16(intrinsics_.width, intrinsics_.height, 1, 0);
  for (std::size_t i = 0; i < metres.size(); ++i) {
    if (std::isfinite(metres[i])) {
      const double raw = std::round(metres[i] / intrinsics_.depthScale);
      frame.depth.data[i] = raw >= 1.0 && raw <= 65535.0 ? static_cast<std::uint16_t>(raw) : 0;
    }
  }
  if (impl_->joints) {
    std::vector<double> q;
    double age = 0.0;
    if (impl_->joints->latest(q, age) && age <= o.jointMaxAge) {
      robot::JointVector joints;
      std::array<double, 7> raw{};
      for (int j = 0; j < robot::kJoints; ++j) {
        joints[j] = q[static_cast<std::size_t>(j)];
        raw[static_cast<std::size_t>(j)] = joints[j];
      }
      frame.joints = raw;
      frame.reportedPose = robot::cameraPose(robot::SawyerModel{}, joints, o.mount);
    }
  }
  return frame;
}

std::string RosCamera::describe() const {
  return "RGB-D camera through ROS (" + impl_->options.colorTopic + ", " + impl_->options.depthTopic + ", " +
         masterUri() + ")";
}

}  // namespace pomeseg::rosbridge
