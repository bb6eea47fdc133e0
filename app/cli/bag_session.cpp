#include "app/cli/bag_session.h"

#include "engine/core/error.h"

#if defined(POMESEG_HAVE_ROS)
#include "engine/rosbridge/realsense_bag.h"
#include "engine/rosbridge/ros_camera.h"
#endif

namespace pomeseg::cli {

nlohmann::json importBagSession(const std::filesystem::path& bag, const std::filesystem::path& out,
                                const BagSessionOptions& options, bool overwrite) {
#if defined(POMESEG_HAVE_ROS)
  rosbridge::BagImportOptions o;
  o.every = options.every;
  o.maxFrames = options.maxFrames;
  o.syncTolerance = options.syncMs / 1000.0;
  o.depthUnits = options.depthUnits;
  const rosbridge::BagImportSummary s = rosbridge::importRealSenseBag(bag, out, o, overwrite);
  return {{"bag", bag.string()},
          {"session", out.string()},
          {"frames", s.frames},
          {"with_pose", s.withPose},
          {"depth_images", s.depthImages},
          {"color_images", s.colorImages},
          {"unmatched", s.unmatched},
          {"depth_topic", s.depthTopic},
          {"color_topic", s.colorTopic},
          {"depth_units", s.depthUnits},
          {"aligned", s.aligned},
          {"sync_ms", s.syncTolerance * 1000.0},
          {"extrinsics_from", s.extrinsicsFrom},
          {"warnings", s.warnings}};
#else
  (void)out;
  (void)options;
  (void)overwrite;
  throw core::InputError(bag.string(), "this pomeseg was built without ROS (POMESEG_WITH_ROS): .bag files need it");
#endif
}

std::unique_ptr<devices::CameraSource> makeRosCamera(const RosCameraCliOptions& options) {
#if defined(POMESEG_HAVE_ROS)
  rosbridge::RosCameraOptions o;
  o.colorTopic = options.colorTopic;
  o.depthTopic = options.depthTopic;
  o.infoTopic = options.infoTopic;
  o.depthUnits = options.depthUnits;
  o.syncTolerance = options.syncMs / 1000.0;
  o.timeout = options.timeout;
  o.mount = options.mount;
  return std::make_unique<rosbridge::RosCamera>(o);
#else
  (void)options;
  throw core::InputError("--camera ros", "this pomeseg was built without ROS (POMESEG_WITH_ROS)");
#endif
}

}  // namespace pomeseg::cli
