/// @brief Forward kinematics and Jacobians of the Sawyer, and the configurable camera mount.
#pragma once

#include "engine/robot/sawyer.h"

#include <Eigen/Geometry>

#include <array>

namespace pomeseg::robot {

/// Every frame of the chain at joint angles q, in `base`.
struct ChainFrames {
  std::array<Eigen::Isometry3d, kJoints> links;  ///< right_l0 .. right_l6 (joint frames after rotation)
  Eigen::Isometry3d hand;                        ///< right_hand
  /// Frame of a link by name ("base", "right_arm_base_link", "head" = right_l0's frame with the
  /// head's fixed offset at pan 0, right_l0..right_l6, right_hand). Identity for unknown names.
  [[nodiscard]] Eigen::Isometry3d frame(const std::string& link) const;
};

/// URDF convention: T_child = T_parent * T_origin(xyz, rpy) * Rz(q).
[[nodiscard]] ChainFrames forwardKinematics(const SawyerModel& model, const JointVector& q);

/// The right_hand pose in `base`.
[[nodiscard]] Eigen::Isometry3d handPose(const SawyerModel& model, const JointVector& q);

/// Geometric Jacobian (rows: linear velocity, angular velocity in base) of a point frame rigidly
/// attached to the hand at `handToTool`.
[[nodiscard]] Eigen::Matrix<double, 6, kJoints> jacobian(const SawyerModel& model, const JointVector& q,
                                                         const Eigen::Isometry3d& handToTool);

/// Where the SR300's optical frame (x right, y down, z forward) sits on right_hand.
/// The default puts the camera 6 cm above the flange axis and 3 cm forward, looking along the
/// tool z axis; change it to match the real bracket.
struct CameraMount {
  Eigen::Isometry3d handToCamera = defaultHandToCamera();
  [[nodiscard]] static Eigen::Isometry3d defaultHandToCamera();
};

/// The first snapshot's camera pose of every scan: 0.42 m forward, 0.3 m up, looking along +x at the row, before
/// anything is known of it (the active scan's start view, and where fixed-pattern scans take the snapshot they aim
/// from).
[[nodiscard]] Eigen::Isometry3d startViewFacingTheRow();

/// Camera optical frame in `base` at q.
[[nodiscard]] Eigen::Isometry3d cameraPose(const SawyerModel& model, const JointVector& q, const CameraMount& mount);

}  // namespace pomeseg::robot
