/// @brief RobotBody: the Sawyer's collision shapes (plus the camera) per link, and their sphere approximation.
#pragma once

#include "engine/robot/kinematics.h"
#include "engine/robot/sawyer.h"

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace pomeseg::planning {

/// Links in chain order: 0 = base (fixed: pedestal, controller box, feet, arm base), 1..7 =
/// right_l0..right_l6, 8 = right_hand (with the camera). The head turns with right_l0 (link 1).
constexpr int kBodyLinks = 9;

struct BodyShape {
  int link = 0;
  robot::CollisionShape shape;  ///< in the link frame
};

/// A sphere of the optimisers' body model, rigidly on a link.
struct BodySphere {
  int link = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< in the link frame
  double radius = 0.0;
};

/// Where the SR300 module and its bracket sit: a box in the camera's optical frame.
struct CameraBody {
  Eigen::Vector3d size{0.14, 0.04, 0.05};   ///< x along the module, y, z along the optical axis
  Eigen::Vector3d offset{0.0, 0.0, -0.02};  ///< box centre in the optical frame (behind the lens)
};

/// Threading: immutable after construction; share freely.
class RobotBody {
 public:
  explicit RobotBody(robot::SawyerModel model = {}, robot::CameraMount mount = {}, CameraBody camera = {});

  [[nodiscard]] const robot::SawyerModel& model() const { return model_; }
  [[nodiscard]] const robot::CameraMount& mount() const { return mount_; }
  [[nodiscard]] const std::vector<BodyShape>& shapes() const { return shapes_; }
  /// Spheres of the moving links (1..8).
  [[nodiscard]] const std::vector<BodySphere>& spheres() const { return spheres_; }
  /// Spheres of the fixed base (pedestal, controller box, arm base), in `base`.
  [[nodiscard]] const std::vector<BodySphere>& baseSpheres() const { return baseSpheres_; }

  /// Pose of every link at q, in `base`.
  [[nodiscard]] std::array<Eigen::Isometry3d, kBodyLinks> linkPoses(const robot::JointVector& q) const;
  /// World centres of all spheres at q and, if asked, their 3×7 position Jacobians.
  void sphereCentres(const robot::JointVector& q, std::vector<Eigen::Vector3d>& centres,
                     std::vector<Eigen::Matrix<double, 3, robot::kJoints>>* jacobians = nullptr) const;
  /// Whether two links may touch (neighbours in the chain, or pairs that touch in every posture).
  [[nodiscard]] bool allowedContact(int a, int b) const;

 private:
  robot::SawyerModel model_;
  robot::CameraMount mount_;
  std::vector<BodyShape> shapes_;
  std::vector<BodySphere> spheres_;
  std::vector<BodySphere> baseSpheres_;
};

}  // namespace pomeseg::planning
