#include "widgets/scan/scan_overlays.h"

#include "engine/robot/kinematics.h"

namespace pomeseg::widgets {

SceneOverlay armLinks(const robot::JointVector& joints, core::Rgb8 color) {
  SceneOverlay o;
  const robot::SawyerModel model;
  const robot::ChainFrames frames = robot::forwardKinematics(model, joints);
  Eigen::Vector3f previous = Eigen::Vector3f::Zero();
  for (const auto& link : frames.links) {
    const Eigen::Vector3f p = link.translation().cast<float>();
    o.thickLines.push_back({previous, p, color});
    previous = p;
  }
  o.thickLines.push_back({previous, frames.hand.translation().cast<float>(), color});
  return o;
}

SceneOverlay viewsOverlay(const std::vector<core::Pose>& cameras, const std::vector<robot::JointVector>& path) {
  SceneOverlay o;
  for (const auto& c : cameras) {
    addFrustum(o, c, {235, 235, 235});
  }
  const robot::SawyerModel model;
  const robot::CameraMount mount;
  for (std::size_t i = 1; i < path.size(); ++i) {
    o.lines.push_back({robot::cameraPose(model, path[i - 1], mount).translation().cast<float>(),
                       robot::cameraPose(model, path[i], mount).translation().cast<float>(),
                       {0, 200, 230}});
  }
  return o;
}

std::shared_ptr<const core::PointCloud> colouredByPart(const core::PointCloud& map,
                                                       const std::vector<std::int32_t>& pointPart,
                                                       const std::vector<core::Rgb8>& partColors) {
  auto out = std::make_shared<core::PointCloud>();
  out->points = map.points;
  out->colors.resize(map.points.size(), core::Rgb8{70, 70, 70});
  for (std::size_t i = 0; i < map.points.size() && i < pointPart.size(); ++i) {
    const std::int32_t part = pointPart[i];
    if (part >= 0 && static_cast<std::size_t>(part) < partColors.size()) {
      out->colors[i] = partColors[static_cast<std::size_t>(part)];
    }
  }
  return out;
}

}  // namespace pomeseg::widgets
