#include "engine/perception/back_projection.h"

#include "engine/core/error.h"

namespace pomeseg::perception {

core::PointCloud backProject(const core::ImageU16& depth, const core::ImageRgb8* color, const core::CameraIntrinsics& k,
                             const std::optional<core::Pose>& pose, const core::ImageU16* labels, int view,
                             const BackProjectionOptions& options) {
  if (const auto problem = k.problem()) {
    throw core::InputError("intrinsics", *problem);
  }
  const auto sizeText = [](int w, int h) { return std::to_string(w) + " x " + std::to_string(h); };
  if (depth.width != k.width || depth.height != k.height || depth.channels != 1) {
    throw core::InputError("depth image", "is " + sizeText(depth.width, depth.height) + ", the intrinsics say " + sizeText(k.width, k.height));
  }
  if (color != nullptr && (color->width != depth.width || color->height != depth.height || color->channels != 3)) {
    throw core::InputError("colour image", "is " + sizeText(color->width, color->height) + ", the depth image is " +
                                               sizeText(depth.width, depth.height) + " (colour must be aligned to depth)");
  }
  if (labels != nullptr && (labels->width != depth.width || labels->height != depth.height)) {
    throw core::InputError("label image", "is " + sizeText(labels->width, labels->height) + ", the depth image is " +
                                              sizeText(depth.width, depth.height));
  }
  const int stride = std::max(1, options.stride);
  core::PointCloud cloud;
  cloud.points.reserve(depth.pixels() / static_cast<std::size_t>(stride * stride));
  std::vector<float> labelValues;
  const core::Pose transform = pose.value_or(core::Pose::Identity());
  const Eigen::Matrix3f r = transform.linear().cast<float>();
  const Eigen::Vector3f t = transform.translation().cast<float>();
  const double scale = k.depthScale;
  for (int v = 0; v < depth.height; v += stride) {
    for (int u = 0; u < depth.width; u += stride) {
      const std::uint16_t raw = depth.at(u, v);
      if (raw == 0) {
        continue;
      }
      const double z = raw * scale;
      if (z < options.minDepth || z > options.maxDepth) {
        continue;
      }
      const Eigen::Vector3f p((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      cloud.points.push_back(r * p + t);
      if (color != nullptr) {
        cloud.colors.push_back({color->at(u, v, 0), color->at(u, v, 1), color->at(u, v, 2)});
      }
      if (labels != nullptr) {
        labelValues.push_back(static_cast<float>(labels->at(u, v)));
      }
    }
  }
  if (labels != nullptr) {
    cloud.fields.push_back({"label", std::move(labelValues)});
  }
  if (view >= 0) {
    cloud.fields.push_back({"view", std::vector<float>(cloud.points.size(), static_cast<float>(view))});
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

}  // namespace pomeseg::perception
