#include "engine/core/pose.h"

#include <cmath>
#include <sstream>

namespace pomeseg::core {

std::array<double, 7> toTum(const Pose& pose) {
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0.0) {
    q.coeffs() = -q.coeffs();
  }
  const Eigen::Vector3d t = pose.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

std::optional<Pose> fromTum(const std::array<double, 7>& v) {
  for (const double x : v) {
    if (!std::isfinite(x)) {
      return std::nullopt;
    }
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    return std::nullopt;
  }
  q.normalize();
  Pose pose = Pose::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return pose;
}

std::optional<Pose> parseTum(const std::string& text) {
  std::istringstream in(text);
  std::array<double, 7> v{};
  for (double& x : v) {
    if (!(in >> x)) {
      return std::nullopt;
    }
  }
  std::string rest;
  if (in >> rest) {
    return std::nullopt;
  }
  return fromTum(v);
}

PoseDifference poseDifference(const Pose& a, const Pose& b) {
  const Pose delta = a.inverse() * b;
  const Eigen::AngleAxisd angle(delta.rotation());
  return {(a.translation() - b.translation()).norm(), std::abs(angle.angle())};
}

Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);  // image right = forward x up  (y down = -up)
  if (x.norm() < 1e-9) {
    x = z.unitOrthogonal();
  }
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

Eigen::Matrix3d rpyToMatrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace pomeseg::core
