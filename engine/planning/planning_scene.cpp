#include "engine/planning/planning_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace pomeseg::planning {
namespace {

double boxSignedDistance(const Eigen::Vector3d& local, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = local.cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

Obstacle Obstacle::box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, const Eigen::Matrix3d& rotation) {
  Obstacle o;
  o.kind = Kind::Box;
  o.pose.linear() = rotation;
  o.pose.translation() = centre;
  o.size = size;
  return o;
}

Obstacle Obstacle::capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  Obstacle o;
  o.kind = Kind::Capsule;
  o.a = a;
  o.b = b;
  o.radius = radius;
  return o;
}

Obstacle Obstacle::sphere(const Eigen::Vector3d& centre, double radius) {
  Obstacle o;
  o.kind = Kind::Sphere;
  o.a = centre;
  o.radius = radius;
  return o;
}

double Obstacle::signedDistance(const Eigen::Vector3d& x) const {
  switch (kind) {
    case Kind::Box:
      return boxSignedDistance(pose.inverse() * x, 0.5 * size);
    case Kind::Capsule: {
      const Eigen::Vector3d ab = b - a;
      const double t = ab.squaredNorm() > 0.0 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      return (x - (a + t * ab)).norm() - radius;
    }
    case Kind::Sphere:
      return (x - a).norm() - radius;
  }
  return std::numeric_limits<double>::infinity();
}

void PlanningScene::addCanopy(const core::PointCloud& map, double voxel, double keepOut) {
  canopyVoxel = voxel;
  std::unordered_set<std::uint64_t> seen;
  const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x + (1 << 20)) & 0x1FFFFFULL) |
           ((static_cast<std::uint64_t>(y + (1 << 20)) & 0x1FFFFFULL) << 21U) |
           ((static_cast<std::uint64_t>(z + (1 << 20)) & 0x1FFFFFULL) << 42U);
  };
  for (const auto& v : canopy) {
    seen.insert(
        key(std::llround(v.x() / voxel - 0.5), std::llround(v.y() / voxel - 0.5), std::llround(v.z() / voxel - 0.5)));
  }
  for (const auto& p : map.points) {
    if (!p.allFinite() || std::hypot(p.x(), p.y()) < keepOut) {
      continue;
    }
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / voxel));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / voxel));
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() / voxel));
    if (seen.insert(key(ix, iy, iz)).second) {
      canopy.emplace_back(static_cast<float>((ix + 0.5) * voxel), static_cast<float>((iy + 0.5) * voxel),
                          static_cast<float>((iz + 0.5) * voxel));
    }
  }
}

double PlanningScene::signedDistance(const Eigen::Vector3d& x) const {
  double d = x.z() - floorZ;
  for (const auto& o : obstacles) {
    d = std::min(d, o.signedDistance(x));
  }
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * canopyVoxel);
  for (const auto& v : canopy) {
    d = std::min(d, boxSignedDistance(x - v.cast<double>(), half));
  }
  return d;
}

}  // namespace pomeseg::planning
