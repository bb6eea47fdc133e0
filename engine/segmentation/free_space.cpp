#include "engine/segmentation/free_space.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace pomeseg::segmentation {

std::map<int, std::vector<Eigen::Vector3d>> pointsByCamera(const core::PointCloud& cloud,
                                                           const SensorViewpoints& viewpoints, std::size_t stride) {
  const core::ScalarField* view = cloud.field("view");
  std::map<int, std::vector<Eigen::Vector3d>> byCamera;
  for (std::size_t i = 0; i < cloud.size(); i += std::max<std::size_t>(1, stride)) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    if (!p.allFinite()) {
      continue;
    }
    int camera = -1;
    if (view != nullptr && i < view->values.size() && std::isfinite(view->values[i])) {
      const int v = static_cast<int>(std::lround(view->values[i]));
      camera = viewpoints.cameraCentres.contains(v) ? v : -1;
    }
    byCamera[camera].push_back(p);
  }
  return byCamera;
}

std::vector<FreeSpaceEvidence> freeSpaceEvidence(const std::vector<Sphere>& spheres, const core::PointCloud& seen,
                                                 const SensorViewpoints& viewpoints, const FreeSpaceOptions& options) {
  std::vector<FreeSpaceEvidence> out(spheres.size());
  if (spheres.empty() || seen.empty()) {
    return out;
  }
  const std::size_t stride = std::max<std::size_t>(1, seen.size() / std::max<std::size_t>(1, options.maxPoints));
  // Each camera's points (strided), so each sphere's silhouette is tested from the camera that took them.
  const std::map<int, std::vector<Eigen::Vector3d>> byCamera = pointsByCamera(seen, viewpoints, stride);
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const Sphere& sphere = spheres[s];
    for (const auto& [camera, points] : byCamera) {
      const Eigen::Vector3d centre = camera >= 0 ? viewpoints.cameraCentres.at(camera) : viewpoints.fallback;
      const Eigen::Vector3d toSphere = sphere.centre - centre;
      const double distance = toSphere.norm();
      if (!(distance > sphere.radius)) {
        continue;  // the camera inside the sphere: no silhouette
      }
      const Eigen::Vector3d axis = toSphere / distance;
      const double halfAngle = std::asin(sphere.radius / distance);
      const double cosCore = std::cos(options.coreFraction * halfAngle);
      for (const auto& p : points) {
        const Eigen::Vector3d ray = p - centre;
        const double range = ray.norm();
        if (!(range > 0.0)) {
          continue;
        }
        const Eigen::Vector3d d = ray / range;
        const double along = d.dot(axis);
        if (along < cosCore) {
          continue;
        }
        // Where the ray enters the sphere: t = d·v − √(r² − |v|² + (d·v)²).
        const double dv = d.dot(toSphere);
        const double disc = sphere.radius * sphere.radius - distance * distance + dv * dv;
        if (disc < 0.0) {
          continue;
        }
        const double entry = dv - std::sqrt(disc);
        ++out[s].rays;
        out[s].seenThrough += range > entry + options.margin ? 1 : 0;
      }
    }
  }
  return out;
}

}  // namespace pomeseg::segmentation
