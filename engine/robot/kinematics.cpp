#include "engine/robot/kinematics.h"

#include "engine/core/pose.h"

namespace pomeseg::robot {
namespace {

Eigen::Isometry3d originTransform(const JointSpec& j) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = core::rpyToMatrix(j.rpy.x(), j.rpy.y(), j.rpy.z());
  t.translation() = j.xyz;
  return t;
}

}  // namespace

Eigen::Isometry3d ChainFrames::frame(const std::string& link) const {
  if (link == "right_hand") {
    return hand;
  }
  if (link == "head") {
    Eigen::Isometry3d head = links[0];
    head.translate(Eigen::Vector3d(0, 0, 0.2965));
    return head;
  }
  const auto& names = SawyerModel::chainLinks();
  for (int i = 0; i < kJoints; ++i) {
    if (names[static_cast<std::size_t>(i) + 1] == link) {
      return links[static_cast<std::size_t>(i)];
    }
  }
  return Eigen::Isometry3d::Identity();  // base and right_arm_base_link (identity mount)
}

ChainFrames forwardKinematics(const SawyerModel& model, const JointVector& q) {
  ChainFrames frames;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();  // base -> right_arm_base_link is identity
  for (int i = 0; i < kJoints; ++i) {
    t = t * originTransform(model.joints()[static_cast<std::size_t>(i)]) *
        Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
    frames.links[static_cast<std::size_t>(i)] = t;
  }
  frames.hand = t * model.l6ToHand();
  return frames;
}

Eigen::Isometry3d handPose(const SawyerModel& model, const JointVector& q) {
  return forwardKinematics(model, q).hand;
}

Eigen::Matrix<double, 6, kJoints> jacobian(const SawyerModel& model, const JointVector& q,
                                           const Eigen::Isometry3d& handToTool) {
  const ChainFrames frames = forwardKinematics(model, q);
  const Eigen::Vector3d tool = (frames.hand * handToTool).translation();
  Eigen::Matrix<double, 6, kJoints> j;
  for (int i = 0; i < kJoints; ++i) {
    const auto& f = frames.links[static_cast<std::size_t>(i)];
    const Eigen::Vector3d axis = f.linear().col(2);
    j.block<3, 1>(0, i) = axis.cross(tool - f.translation());
    j.block<3, 1>(3, i) = axis;
  }
  return j;
}

Eigen::Isometry3d CameraMount::defaultHandToCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.0, -0.06, 0.03);
  return t;
}

Eigen::Isometry3d cameraPose(const SawyerModel& model, const JointVector& q, const CameraMount& mount) {
  return handPose(model, q) * mount.handToCamera;
}

Eigen::Isometry3d startViewFacingTheRow() {
  return core::lookAt(Eigen::Vector3d(0.42, 0.0, 0.3), Eigen::Vector3d(1.2, 0.0, 0.3), Eigen::Vector3d::UnitZ());
}

}  // namespace pomeseg::robot
