#include "engine/segmentation/part_observations.h"

#include <cmath>
#include <limits>

namespace pomeseg::segmentation {

std::vector<Eigen::Vector3d> partViewpoints(const perception::PartSet& parts, const core::PointCloud& map,
                                            const SensorViewpoints& viewpoints) {
  std::vector<Eigen::Vector3d> out(parts.parts.size(), viewpoints.fallback);
  const core::ScalarField* view = map.field("view");
  if (view == nullptr || viewpoints.cameraCentres.empty()) {
    return out;
  }
  for (std::size_t i = 0; i < parts.parts.size(); ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int seen = 0;
    for (const std::uint32_t point : parts.parts[i].points) {
      if (point >= view->values.size() || !std::isfinite(view->values[point])) {
        continue;
      }
      const auto it = viewpoints.cameraCentres.find(static_cast<int>(std::lround(view->values[point])));
      if (it != viewpoints.cameraCentres.end()) {
        sum += it->second;
        ++seen;
      }
    }
    if (seen > 0) {
      out[i] = sum / seen;
    }
  }
  return out;
}

std::vector<PartObservation> observationsFromParts(const perception::PartSet& parts, const Eigen::Vector3d& viewpoint,
                                                   int perPart) {
  return observationsFromParts(parts, std::vector<Eigen::Vector3d>(parts.parts.size(), viewpoint), perPart);
}

std::vector<PartObservation> observationsFromParts(const perception::PartSet& parts,
                                                   const std::vector<Eigen::Vector3d>& viewpoints, int perPart) {
  std::vector<PartObservation> out;
  out.reserve(parts.parts.size());
  for (std::size_t index = 0; index < parts.parts.size(); ++index) {
    const auto& p = parts.parts[index];
    const Eigen::Vector3d viewpoint =
        index < viewpoints.size() ? viewpoints[index]
                                  : (viewpoints.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(viewpoints.back()));
    PartObservation o;
    o.part = p.id;
    o.centroid = p.centroid.cast<double>();
    o.memberPoints = p.points.size();
    Eigen::Vector3d n = p.normal.cast<double>();
    if (!n.allFinite() || n.norm() < 1e-9) {
      n = (viewpoint - o.centroid).normalized();
    }
    o.normal = n.dot(viewpoint - o.centroid) >= 0.0 ? n.normalized() : Eigen::Vector3d(-n.normalized());
    o.points.push_back(o.centroid);
    // Farthest-point sampling over the voxel centroids.
    std::vector<double> nearest(p.voxels.size(), std::numeric_limits<double>::infinity());
    for (int k = 1; k < perPart && static_cast<std::size_t>(k) <= p.voxels.size(); ++k) {
      const Eigen::Vector3d& last = o.points.back();
      std::size_t best = 0;
      double bestDistance = -1.0;
      for (std::size_t v = 0; v < p.voxels.size(); ++v) {
        nearest[v] = std::min(nearest[v], (p.voxels[v].cast<double>() - last).squaredNorm());
        if (nearest[v] > bestDistance) {
          bestDistance = nearest[v];
          best = v;
        }
      }
      if (bestDistance < 1e-10) {
        break;
      }
      o.points.push_back(p.voxels[best].cast<double>());
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace pomeseg::segmentation
