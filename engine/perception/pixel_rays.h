/// @brief PixelRays: the normalised viewing ray of every pixel of a camera, with lens distortion removed.
#pragma once

#include "engine/core/intrinsics.h"

#include <Eigen/Core>

#include <vector>

namespace pomeseg::perception {

/// For each pixel (u, v), the ray (x, y, 1) in the camera optical frame such that a depth z gives
/// the point (x z, y z, z). Distortion models (intrinsics.json "distortion.model"):
/// - "" or "none": pinhole;
/// - "brown_conrady", "plumb_bob", "opencv": OpenCV's k1 k2 p1 p2 [k3], inverted iteratively;
/// - "inverse_brown_conrady": librealsense's model for depth streams (k1 k2 p1 p2 k3), applied
///   directly as rs2_deproject_pixel_to_point does.
/// Throws core::InputError for an unknown model or bad coefficients, naming them.
///
/// Threading: immutable after construction.
class PixelRays {
 public:
  explicit PixelRays(const core::CameraIntrinsics& intrinsics);

  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const Eigen::Vector2f& at(int u, int v) const {
    return rays_[static_cast<std::size_t>(v) * intrinsics_.width + u];
  }

 private:
  core::CameraIntrinsics intrinsics_;
  std::vector<Eigen::Vector2f> rays_;
};

}  // namespace pomeseg::perception
