#include "widgets/scan/scan_overlays.h"

#include "engine/robot/kinematics.h"

namespace pomeseg::widgets {

SceneOverlay armLinks(const robot::JointVector& joints, core::Rgb8 color, bool volumes) {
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
  if (!volumes) {
    return o;
  }
  // The links' volumes: the model's collision capsules and spheres of the arm and its head (not the pedestal and the
  // controller), a little lighter than the centre line so both show.
  const core::Rgb8 shade{static_cast<std::uint8_t>(color.r + (255 - color.r) / 4),
                         static_cast<std::uint8_t>(color.g + (255 - color.g) / 4),
                         static_cast<std::uint8_t>(color.b + (255 - color.b) / 4)};
  SceneOverlay::Mesh links;
  for (const robot::CollisionShape& shape : model.collisionShapes()) {
    if (shape.link == "base" || shape.kind == robot::CollisionShape::Kind::Box) {
      continue;
    }
    const Eigen::Isometry3d frame = frames.frame(shape.link);
    const Eigen::Vector3d half = shape.kind == robot::CollisionShape::Kind::Capsule
                                     ? Eigen::Vector3d(0.0, 0.0, shape.length / 2.0)
                                     : Eigen::Vector3d::Zero();
    addCapsule(links, (frame * (shape.centre - half)).cast<float>(), (frame * (shape.centre + half)).cast<float>(),
               static_cast<float>(shape.radius), shade, 10);
  }
  o.solids.push_back(std::move(links));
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
