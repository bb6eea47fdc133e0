/// @brief Back-projection of an RGB-D frame (depth + aligned colour + intrinsics) to a coloured point cloud.
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"
#include "engine/perception/pixel_rays.h"

#include <limits>
#include <optional>

namespace pomeseg::perception {

struct BackProjectionOptions {
  double minDepth = 0.0;  ///< m; nearer pixels are skipped
  double maxDepth = std::numeric_limits<double>::infinity();
  int stride = 1;  ///< use every stride-th pixel in u and v
};

/// Pixels with depth 0 are skipped. Without `pose` the cloud is in the camera optical frame;
/// with it, in the pose's frame (base). `color` (if given) must match the depth size; `labels`
/// (if given) become the "label" field; `view` (if >= 0) becomes the "view" field.
/// Throws core::InputError when sizes or intrinsics do not fit.
[[nodiscard]] core::PointCloud backProject(const core::ImageU16& depth, const core::ImageRgb8* color,
                                           const core::CameraIntrinsics& intrinsics,
                                           const std::optional<core::Pose>& pose = {},
                                           const core::ImageU16* labels = nullptr, int view = -1,
                                           const BackProjectionOptions& options = {});

/// The same with precomputed rays (reuse them across the frames of one camera: distortion
/// removal is computed once).
[[nodiscard]] core::PointCloud backProject(const core::ImageU16& depth, const core::ImageRgb8* color,
                                           const PixelRays& rays, const std::optional<core::Pose>& pose = {},
                                           const core::ImageU16* labels = nullptr, int view = -1,
                                           const BackProjectionOptions& options = {});

/// Metric float depth (e.g. 32FC1 from ROS, or TIFF/EXR): metres, and 0, NaN or infinity mean
/// "no depth". depth_scale is not used.
[[nodiscard]] core::PointCloud backProject(const core::ImageF32& depth, const core::ImageRgb8* color,
                                           const PixelRays& rays, const std::optional<core::Pose>& pose = {},
                                           const core::ImageU16* labels = nullptr, int view = -1,
                                           const BackProjectionOptions& options = {});

}  // namespace pomeseg::perception
