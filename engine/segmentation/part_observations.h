/// @brief PartObservation: what one supervoxel contributes to the GPIS mixture (surface points, outward normal).
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/perception/supervoxels.h"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <vector>

namespace pomeseg::segmentation {

/// The zero-level-set observations of one part: its centroid and up to `perPart - 1` of its voxel
/// centroids, spread by farthest-point sampling. No off-surface points are added: the sphere
/// prior mean already says which side is inside (documented in docs/segmentation.md). The normal
/// is oriented towards the camera that saw the part (the sensor saw the outside of the fruit).
struct PartObservation {
  std::uint32_t part = 0;  ///< id in the PartSet
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward (towards the viewpoint)
  std::vector<Eigen::Vector3d> points;
  /// The implicit surface's observed value at each of `points` (empty: 0 at every one, the skin). Off-surface
  /// observations (f = ±d along the normal) and the shape moves' Geweke test use it; the sphere refit and the
  /// new-fruit table assume the skin.
  std::vector<double> values;
  std::size_t memberPoints = 0;  ///< map points of the part
};

/// Whether `centre` lies behind the part, on the inner side of its outward normal: the camera sees a fruit's outside,
/// so a sphere centred in front of a part cannot have produced it.
[[nodiscard]] inline bool centreBehind(const PartObservation& part, const Eigen::Vector3d& centre) {
  return (centre - part.centroid).dot(part.normal) < 0.0;
}

/// Where the sensor was: camera centres by the map's "view" field (the frame index), and a
/// fallback for parts whose points carry no view (a single cloud: its sensor origin).
struct SensorViewpoints {
  Eigen::Vector3d fallback = Eigen::Vector3d::Zero();
  std::map<int, Eigen::Vector3d> cameraCentres;
};

/// Per part: the mean centre of the cameras that saw its points (each point counts once, by its
/// "view"), or the fallback when the map has no view field or the views are unknown.
[[nodiscard]] std::vector<Eigen::Vector3d> partViewpoints(const perception::PartSet& parts, const core::PointCloud& map,
                                                          const SensorViewpoints& viewpoints);

/// `viewpoints[i]`: where part i was seen from (see partViewpoints).
[[nodiscard]] std::vector<PartObservation> observationsFromParts(const perception::PartSet& parts,
                                                                 const std::vector<Eigen::Vector3d>& viewpoints,
                                                                 int perPart = 4);
/// Every part seen from one place.
[[nodiscard]] std::vector<PartObservation> observationsFromParts(const perception::PartSet& parts,
                                                                 const Eigen::Vector3d& viewpoint, int perPart = 4);

}  // namespace pomeseg::segmentation
