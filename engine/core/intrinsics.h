/// @brief CameraIntrinsics: pinhole intrinsics and depth scale of an RGB-D camera (intrinsics.json).
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace pomeseg::core {

/// Pinhole model with the image's pixel centres at integer coordinates (u, v) = (column, row).
/// `depthScale` is metres per raw depth unit (0.001 for millimetre PNGs, 0.000124986647 for the
/// SR300). Distortion is carried (model name and coefficients) but the simulator renders without.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 475.0;
  double fy = 475.0;
  double cx = 310.0;
  double cy = 245.0;
  double depthScale = 0.000124986647;
  std::string distortionModel;  ///< "" when none
  std::vector<double> distortionCoeffs;
  /// The camera model (a core::cameraProfiles() name, intrinsics.json / session.json "camera_profile"): its range and
  /// noise set the processing defaults of runs on these frames. "" when not stated.
  std::string cameraProfile;

  /// Ray direction (z = 1) through pixel (u, v) in the camera optical frame.
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  /// Pixel of a point in the camera optical frame (z > 0).
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  /// Empty when usable; otherwise the reason (zeros, negatives, NaN, absurd sizes).
  [[nodiscard]] std::optional<std::string> problem() const;
  friend bool operator==(const CameraIntrinsics&, const CameraIntrinsics&) = default;
};

/// The SR300 depth stream at 640x480 (docs/hardware.md, "The SR300"), the simulator's camera.
[[nodiscard]] CameraIntrinsics sr300Intrinsics();

}  // namespace pomeseg::core
