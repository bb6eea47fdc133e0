#include "engine/perception/back_projection.h"

#include "engine/core/error.h"

#include <cmath>

namespace pomeseg::perception {

namespace {

template <typename DepthImage, typename ToMetres>
core::PointCloud project(const DepthImage& depth, const core::ImageRgb8* color, const PixelRays& rays,
                         const std::optional<core::Pose>& pose, const core::ImageU16* labels, int view,
                         const BackProjectionOptions& options, ToMetres toMetres) {
  const core::CameraIntrinsics& k = rays.intrinsics();
  const auto sizeText = [](int w, int h) { return std::to_string(w) + " x " + std::to_string(h); };
  if (depth.width != k.width || depth.height != k.height || depth.channels != 1) {
    throw core::InputError("depth image", "is " + sizeText(depth.width, depth.height) + ", the intrinsics say " +
                                              sizeText(k.width, k.height));
  }
  if (color != nullptr && (color->width != depth.width || color->height != depth.height || color->channels != 3)) {
    throw core::InputError("colour image", "is " + sizeText(color->width, color->height) + ", the depth image is " +
                                               sizeText(depth.width, depth.height) +
                                               " (colour must be aligned to depth)");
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
  for (int v = 0; v < depth.height; v += stride) {
    for (int u = 0; u < depth.width; u += stride) {
      const double z = toMetres(depth.at(u, v));
      if (!(z > 0.0) || !std::isfinite(z) || z < options.minDepth || z > options.maxDepth) {
        continue;
      }
      const Eigen::Vector2f& ray = rays.at(u, v);
      const auto zf = static_cast<float>(z);
      const Eigen::Vector3f p(ray.x() * zf, ray.y() * zf, zf);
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

}  // namespace

core::PointCloud backProject(const core::ImageU16& depth, const core::ImageRgb8* color, const core::CameraIntrinsics& k,
                             const std::optional<core::Pose>& pose, const core::ImageU16* labels, int view,
                             const BackProjectionOptions& options) {
  return backProject(depth, color, PixelRays(k), pose, labels, view, options);
}

core::PointCloud backProject(const core::ImageU16& depth, const core::ImageRgb8* color, const PixelRays& rays,
                             const std::optional<core::Pose>& pose, const core::ImageU16* labels, int view,
                             const BackProjectionOptions& options) {
  const double scale = rays.intrinsics().depthScale;
  return project(depth, color, rays, pose, labels, view, options, [scale](std::uint16_t raw) { return raw * scale; });
}

core::PointCloud backProject(const core::ImageF32& depth, const core::ImageRgb8* color, const PixelRays& rays,
                             const std::optional<core::Pose>& pose, const core::ImageU16* labels, int view,
                             const BackProjectionOptions& options) {
  return project(depth, color, rays, pose, labels, view, options,
                 [](float metres) { return static_cast<double>(metres); });
}

}  // namespace pomeseg::perception
