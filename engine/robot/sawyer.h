/// @brief SawyerModel: the Rethink Sawyer's kinematic chain, limits, named poses and collision primitives.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::robot {

constexpr int kJoints = 7;
using JointVector = Eigen::Matrix<double, kJoints, 1>;
/// The joints as recorded frames and sessions carry them (right_j0..right_j6), and back.
using JointArray = std::array<double, kJoints>;
[[nodiscard]] inline JointVector jointsFromArray(const JointArray& joints) {
  return Eigen::Map<const JointVector>(joints.data());
}
[[nodiscard]] inline JointArray jointsToArray(const JointVector& q) {
  JointArray out{};
  Eigen::Map<JointVector>(out.data()) = q;
  return out;
}

/// One revolute joint: parent -> child via origin (xyz, rpy), rotating about the child's local z.
struct JointSpec {
  std::string name;
  std::string parent;
  std::string child;
  Eigen::Vector3d xyz;
  Eigen::Vector3d rpy;
  double lower = 0.0;
  double upper = 0.0;
  double maxVelocity = 0.0;      ///< rad/s (URDF)
  double maxAcceleration = 0.0;  ///< rad/s² (sawyer_gazebo acceleration_limits.yaml)
};

/// A collision shape in a link frame: a sphere (radius) or a capsule along local z (length, radius),
/// or a box (size). Cylinders of the URDF are modelled as capsules of the same radius.
struct CollisionShape {
  enum class Kind { Sphere, Capsule, Box };
  std::string link;
  Kind kind = Kind::Sphere;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double length = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// The Sawyer as in RethinkRobotics/sawyer_robot (sawyer_base.urdf.xacro, release 5.3.0).
/// Threading: immutable after construction; share freely.
class SawyerModel {
 public:
  SawyerModel();

  [[nodiscard]] const std::array<JointSpec, kJoints>& joints() const { return joints_; }
  [[nodiscard]] static const std::array<std::string, kJoints>& jointNames();
  /// right_l6 -> right_hand (the flange / tool frame).
  [[nodiscard]] const Eigen::Isometry3d& l6ToHand() const { return l6ToHand_; }
  [[nodiscard]] JointVector lowerLimits() const;
  [[nodiscard]] JointVector upperLimits() const;
  [[nodiscard]] JointVector velocityLimits() const;
  [[nodiscard]] JointVector accelerationLimits() const;
  [[nodiscard]] bool withinLimits(const JointVector& q, double margin = 0.0) const;
  /// The first joint outside its limits, with a message, or nullopt.
  [[nodiscard]] std::optional<std::string> limitViolation(const JointVector& q) const;

  /// "neutral" or "shipping" (sawyer_description/params/named_poses.yaml).
  [[nodiscard]] static std::optional<JointVector> namedPose(const std::string& name);

  [[nodiscard]] const std::vector<CollisionShape>& collisionShapes() const { return shapes_; }
  /// Link names in chain order: right_arm_base_link, right_l0 .. right_l6, right_hand.
  [[nodiscard]] static const std::vector<std::string>& chainLinks();

 private:
  std::array<JointSpec, kJoints> joints_;
  Eigen::Isometry3d l6ToHand_;
  std::vector<CollisionShape> shapes_;
};

}  // namespace pomeseg::robot
