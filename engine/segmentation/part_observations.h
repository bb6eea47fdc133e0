/// @brief PartObservation: what one supervoxel contributes to the GPIS mixture (surface points, outward normal).
#pragma once

#include "engine/perception/supervoxels.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pomeseg::segmentation {

/// The zero-level-set observations of one part: its centroid and up to `perPart - 1` of its voxel
/// centroids, spread by farthest-point sampling. No off-surface points are added: the sphere
/// prior mean already says which side is inside (documented in docs/segmentation.md). The normal
/// is oriented towards the viewpoint (the sensor saw the outside of the fruit).
struct PartObservation {
  std::uint32_t part = 0;  ///< id in the PartSet
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward (towards the viewpoint)
  std::vector<Eigen::Vector3d> points;
  std::size_t memberPoints = 0;  ///< map points of the part
};

[[nodiscard]] std::vector<PartObservation> observationsFromParts(const perception::PartSet& parts, const Eigen::Vector3d& viewpoint,
                                                                int perPart = 4);

}  // namespace pomeseg::segmentation
