/// @brief Rigid poses: TUM "tx ty tz qx qy qz qw" conversion, composition helpers and pose differences.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>

namespace pomeseg::core {

using Pose = Eigen::Isometry3d;

/// [tx ty tz qx qy qz qw] of a pose (TUM RGB-D trajectory order); qw >= 0.
[[nodiscard]] std::array<double, 7> toTum(const Pose& pose);
/// Pose from [tx ty tz qx qy qz qw]. Returns nullopt for non-finite values or a quaternion whose
/// norm is not within 1e-3 of 1 (a slightly off norm is renormalised).
[[nodiscard]] std::optional<Pose> fromTum(const std::array<double, 7>& values);
/// Parses "tx ty tz qx qy qz qw" (blank-separated); nullopt when malformed.
[[nodiscard]] std::optional<Pose> parseTum(const std::string& text);

/// Translation distance (m) and rotation angle (rad) between two poses.
struct PoseDifference {
  double translation = 0.0;
  double rotation = 0.0;
};
[[nodiscard]] PoseDifference poseDifference(const Pose& a, const Pose& b);

/// A pose looking from `eye` toward `target` in the camera optical convention (z forward, y down),
/// with image "up" (−y) as close to `up` as possible.
[[nodiscard]] Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

/// Rotation from roll/pitch/yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
[[nodiscard]] Eigen::Matrix3d rpyToMatrix(double roll, double pitch, double yaw);

}  // namespace pomeseg::core
