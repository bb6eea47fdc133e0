#include "engine/robot/sawyer.h"

#include "engine/core/pose.h"

#include <cmath>
#include <numbers>

namespace pomeseg::robot {
namespace {
constexpr double kPi = std::numbers::pi;
}

SawyerModel::SawyerModel() {
  // name, parent, child, xyz, rpy, lower, upper, velocity, acceleration
  joints_ = {{
      {"right_j0", "right_arm_base_link", "right_l0", {0, 0, 0.08}, {0, 0, 0}, -3.0503, 3.0503, 1.74, 10.0},
      {"right_j1", "right_l0", "right_l1", {0.081, 0.05, 0.237}, {-kPi / 2, kPi / 2, 0}, -3.8095, 2.2736, 1.328, 8.0},
      {"right_j2", "right_l1", "right_l2", {0, -0.14, 0.1425}, {kPi / 2, 0, 0}, -3.0426, 3.0426, 1.957, 10.0},
      {"right_j3", "right_l2", "right_l3", {0, -0.042, 0.26}, {-kPi / 2, 0, 0}, -3.0439, 3.0439, 1.957, 10.0},
      {"right_j4", "right_l3", "right_l4", {0, -0.125, -0.1265}, {kPi / 2, 0, 0}, -2.9761, 2.9761, 3.485, 12.0},
      {"right_j5", "right_l4", "right_l5", {0, 0.031, 0.275}, {-kPi / 2, 0, 0}, -2.9761, 2.9761, 3.485, 12.0},
      {"right_j6",
       "right_l5",
       "right_l6",
       {0, -0.11, 0.1053},
       {-kPi / 2, -0.17453, 3.1416},
       -4.7124,
       4.7124,
       4.545,
       12.0},
  }};
  l6ToHand_ = Eigen::Isometry3d::Identity();
  l6ToHand_.translation() = Eigen::Vector3d(0, 0, 0.0245);
  l6ToHand_.linear() = core::rpyToMatrix(0, 0, 1.570796);

  using Kind = CollisionShape::Kind;
  const auto sphere = [](const char* link, Eigen::Vector3d c, double r) {
    return CollisionShape{link, Kind::Sphere, c, r, 0.0, {}};
  };
  const auto capsule = [](const char* link, Eigen::Vector3d c, double length, double r) {
    return CollisionShape{link, Kind::Capsule, c, r, length, {}};
  };
  const auto box = [](const char* link, Eigen::Vector3d c, Eigen::Vector3d size) {
    return CollisionShape{link, Kind::Box, c, 0.0, 0.0, size};
  };
  shapes_ = {
      capsule("base", {-0.02, 0, -0.29}, 0.62, 0.18),         // pedestal (link "pedestal" is fixed to base)
      box("base", {-0.325, 0, -0.38}, {0.22, 0.40, 0.53}),    // controller box
      box("base", {-0.1225, 0, -0.758}, {0.77, 0.70, 0.31}),  // pedestal feet
      capsule("right_arm_base_link", {0, 0, 0.12}, 0.24, 0.08),
      sphere("right_l0", {0.08, 0, 0.23}, 0.07),
      sphere("head", {0, 0, 0.08}, 0.18),
      sphere("right_l1", {0, 0, 0.1225}, 0.07),
      capsule("right_l1", {0, 0, 0.035}, 0.14, 0.07),  // right_l1_2
      capsule("right_l2", {0, 0, 0.08}, 0.34, 0.06),
      sphere("right_l2", {0, 0, 0.26}, 0.06),  // right_l2_2
      sphere("right_l3", {0, -0.01, -0.12}, 0.06),
      capsule("right_l4", {0, 0, 0.11}, 0.30, 0.045),
      sphere("right_l4", {0, 0.01, 0.26}, 0.06),  // right_l4_2
      sphere("right_l5", {0, 0, 0.10}, 0.06),
      capsule("right_l6", {0, 0.015, -0.01}, 0.05, 0.055),
      capsule("right_hand", {0, 0, 0.02}, 0.03, 0.035),
  };
}

const std::array<std::string, kJoints>& SawyerModel::jointNames() {
  static const std::array<std::string, kJoints> names = {"right_j0", "right_j1", "right_j2", "right_j3",
                                                         "right_j4", "right_j5", "right_j6"};
  return names;
}

const std::vector<std::string>& SawyerModel::chainLinks() {
  static const std::vector<std::string> links = {
      "right_arm_base_link", "right_l0", "right_l1", "right_l2", "right_l3", "right_l4", "right_l5", "right_l6",
      "right_hand"};
  return links;
}

JointVector SawyerModel::lowerLimits() const {
  JointVector v;
  for (int i = 0; i < kJoints; ++i) {
    v[i] = joints_[i].lower;
  }
  return v;
}

JointVector SawyerModel::upperLimits() const {
  JointVector v;
  for (int i = 0; i < kJoints; ++i) {
    v[i] = joints_[i].upper;
  }
  return v;
}

JointVector SawyerModel::velocityLimits() const {
  JointVector v;
  for (int i = 0; i < kJoints; ++i) {
    v[i] = joints_[i].maxVelocity;
  }
  return v;
}

JointVector SawyerModel::accelerationLimits() const {
  JointVector v;
  for (int i = 0; i < kJoints; ++i) {
    v[i] = joints_[i].maxAcceleration;
  }
  return v;
}

bool SawyerModel::withinLimits(const JointVector& q, double margin) const {
  for (int i = 0; i < kJoints; ++i) {
    if (!std::isfinite(q[i]) || q[i] < joints_[i].lower + margin || q[i] > joints_[i].upper - margin) {
      return false;
    }
  }
  return true;
}

std::optional<std::string> SawyerModel::limitViolation(const JointVector& q) const {
  for (int i = 0; i < kJoints; ++i) {
    if (!std::isfinite(q[i])) {
      return joints_[i].name + " is not a finite number";
    }
    if (q[i] < joints_[i].lower || q[i] > joints_[i].upper) {
      return joints_[i].name + " = " + std::to_string(q[i]) + " rad is outside [" + std::to_string(joints_[i].lower) +
             ", " + std::to_string(joints_[i].upper) + "]";
    }
  }
  return std::nullopt;
}

std::optional<JointVector> SawyerModel::namedPose(const std::string& name) {
  JointVector q;
  if (name == "neutral") {
    q << 0, -1.18, 0, 2.18, 0, 0.57, 3.3161;
    return q;
  }
  if (name == "shipping") {
    q << 0, -1.57, 0, 2.79, 0, -2.79, 3.3161;
    return q;
  }
  if (name == "zero") {
    q.setZero();
    return q;
  }
  return std::nullopt;
}

}  // namespace pomeseg::robot
