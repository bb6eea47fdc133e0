/// @brief ObstacleCost: the body spheres' clearance in the distance field, with joint-space Jacobians, shared by the
/// optimisers.
#pragma once

#include "engine/planning/distance_field.h"
#include "engine/planning/robot_body.h"

#include <vector>

namespace pomeseg::planning {

/// Clearance of one sphere: d = field distance − radius, and ∂d/∂q (1×7).
struct SphereClearance {
  double distance = 0.0;
  Eigen::Matrix<double, 1, robot::kJoints> gradient = Eigen::Matrix<double, 1, robot::kJoints>::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d fieldGradient = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, robot::kJoints> jacobian = Eigen::Matrix<double, 3, robot::kJoints>::Zero();
};

/// Each sphere's clearance is the smaller of its distance to the scene (the field) and to the
/// robot itself: base spheres and spheres of links that must not touch it, plus `selfShift`
/// (an optimiser with a wide obstacle margin shifts self distances up, so that links which are
/// normally close are not pushed apart; the FCL check after optimisation has the final word).
///
/// Threading: holds scratch buffers; one per thread.
class ObstacleCost {
 public:
  ObstacleCost(const RobotBody& body, const DistanceField& field, double selfShift = 0.0);

  /// Every sphere's clearance at q (with Jacobians when `withGradient`).
  const std::vector<SphereClearance>& evaluate(const robot::JointVector& q, bool withGradient = true);
  /// The smallest sphere clearance at q.
  [[nodiscard]] double minClearance(const robot::JointVector& q);
  [[nodiscard]] std::size_t spheres() const { return body_.spheres().size(); }

 private:
  const RobotBody& body_;
  const DistanceField& field_;
  double selfShift_;
  std::vector<std::vector<std::size_t>> selfPartners_;  ///< per sphere: spheres of links it must not touch
  std::vector<std::vector<std::size_t>> basePartners_;  ///< per sphere: base spheres it must not touch
  std::vector<Eigen::Vector3d> centres_;
  std::vector<Eigen::Matrix<double, 3, robot::kJoints>> jacobians_;
  std::vector<SphereClearance> out_;
};

/// The straight joint-space line start → goal with `points` waypoints (both ends included).
[[nodiscard]] std::vector<robot::JointVector> straightLine(const robot::JointVector& start,
                                                           const robot::JointVector& goal, int points);

}  // namespace pomeseg::planning
