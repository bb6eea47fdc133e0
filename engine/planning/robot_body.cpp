#include "engine/planning/robot_body.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::planning {
namespace {

int linkIndex(const std::string& name) {
  if (name == "base" || name == "right_arm_base_link") {
    return 0;
  }
  if (name == "head") {
    return 1;
  }
  if (name == "right_hand") {
    return 8;
  }
  for (int i = 0; i < robot::kJoints; ++i) {
    if (name == "right_l" + std::to_string(i)) {
      return i + 1;
    }
  }
  return 0;
}

}  // namespace

RobotBody::RobotBody(robot::SawyerModel model, robot::CameraMount mount, CameraBody camera)
    : model_(std::move(model)), mount_(std::move(mount)) {
  for (robot::CollisionShape shape : model_.collisionShapes()) {
    const int link = linkIndex(shape.link);
    if (shape.link == "head") {
      shape.centre += Eigen::Vector3d(0, 0, 0.2965);  // the head frame sits above right_l0's
    }
    shapes_.push_back({link, shape});
  }
  // The camera module and bracket, on the hand.
  robot::CollisionShape cam;
  cam.link = "right_hand";
  cam.kind = robot::CollisionShape::Kind::Box;
  cam.centre = mount_.handToCamera * camera.offset;
  cam.size = camera.size;  // axis-aligned in the hand frame (the default mount has no rotation)
  shapes_.push_back({8, cam});

  // Spheres for the optimisers: every moving shape, capsules as overlapping spheres.
  for (const auto& [link, shape] : shapes_) {
    std::vector<BodySphere>& target = link == 0 ? baseSpheres_ : spheres_;
    switch (shape.kind) {
      case robot::CollisionShape::Kind::Sphere:
        target.push_back({link, shape.centre, shape.radius});
        break;
      case robot::CollisionShape::Kind::Capsule: {
        const int count = std::max(2, static_cast<int>(std::ceil(shape.length / shape.radius)) + 1);
        for (int k = 0; k < count; ++k) {
          const double t = -0.5 * shape.length + shape.length * k / (count - 1);
          target.push_back({link, shape.centre + Eigen::Vector3d(0, 0, t), shape.radius});
        }
        break;
      }
      case robot::CollisionShape::Kind::Box: {
        // Along the longest axis, spheres enclosing the cross-section.
        int axis = 0;
        shape.size.maxCoeff(&axis);
        Eigen::Vector3d cross = shape.size;
        cross[axis] = 0.0;
        const double radius = 0.5 * cross.norm();
        const int count = std::max(2, static_cast<int>(std::ceil(shape.size[axis] / radius)) + 1);
        for (int k = 0; k < count; ++k) {
          Eigen::Vector3d c = shape.centre;
          c[axis] += -0.5 * shape.size[axis] + shape.size[axis] * k / (count - 1);
          target.push_back({link, c, radius});
        }
        break;
      }
    }
  }
}

std::array<Eigen::Isometry3d, kBodyLinks> RobotBody::linkPoses(const robot::JointVector& q) const {
  const robot::ChainFrames frames = robot::forwardKinematics(model_, q);
  std::array<Eigen::Isometry3d, kBodyLinks> poses;
  poses[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < robot::kJoints; ++i) {
    poses[static_cast<std::size_t>(i) + 1] = frames.links[static_cast<std::size_t>(i)];
  }
  poses[8] = frames.hand;
  return poses;
}

void RobotBody::sphereCentres(const robot::JointVector& q, std::vector<Eigen::Vector3d>& centres,
                              std::vector<Eigen::Matrix<double, 3, robot::kJoints>>* jacobians) const {
  const auto poses = linkPoses(q);
  centres.resize(spheres_.size());
  if (jacobians != nullptr) {
    jacobians->resize(spheres_.size());
  }
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    const auto& sphere = spheres_[s];
    const Eigen::Vector3d p = poses[static_cast<std::size_t>(sphere.link)] * sphere.centre;
    centres[s] = p;
    if (jacobians != nullptr) {
      auto& j = (*jacobians)[s];
      j.setZero();
      const int moving = std::min(sphere.link, robot::kJoints);  // joints 0..link-1 move it
      for (int k = 0; k < moving; ++k) {
        const Eigen::Isometry3d& frame = poses[static_cast<std::size_t>(k) + 1];
        j.col(k) = frame.linear().col(2).cross(p - frame.translation());
      }
    }
  }
}

bool RobotBody::allowedContact(int a, int b) const {
  if (a > b) {
    std::swap(a, b);
  }
  if (b - a <= 1) {
    return true;
  }
  // The shoulder (right_l1) sits in the base's and the head's envelope in every posture, and
  // the wrist links overlap their second neighbours by construction of the URDF shapes.
  return (a == 0 && b == 2) || b - a == 2;
}

}  // namespace pomeseg::planning
