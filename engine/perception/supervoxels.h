/// @brief Supervoxel over-segmentation (PCL's VCCS) into parts with centroid, normal, colour, members, adjacency.
#pragma once

#include "engine/core/point_cloud.h"

#include <Eigen/Core>

#include <cstdint>
#include <utility>
#include <vector>

namespace pomeseg::perception {

struct SupervoxelOptions {
  double voxelResolution = 0.004;  ///< m (the octree voxel)
  double seedResolution = 0.025;   ///< m (≈ the size of a part); several parts per 70–90 mm apple
  double colorImportance = 0.2;
  double spatialImportance = 0.4;
  double normalImportance = 1.0;
  int refineIterations = 0;   ///< extra VCCS refinement passes (0: none)
  std::size_t minPoints = 1;  ///< parts with fewer member points are dropped (their points unassigned)
};

/// One supervoxel.
struct Part {
  std::uint32_t id = 0;  ///< 0..parts-1, stable for a given input and options
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  ///< unit (sign arbitrary)
  core::Rgb8 meanColor;
  std::vector<std::uint32_t> points;    ///< indices into the input cloud
  std::vector<Eigen::Vector3f> voxels;  ///< the part's voxel centroids (a sub-sampled surface)
};

struct PartSet {
  std::vector<Part> parts;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacency;  ///< (a, b) with a < b, each once
  std::vector<std::int32_t> pointPart;                             ///< per input point: its part id, or -1
  SupervoxelOptions options;
  [[nodiscard]] std::vector<std::uint32_t> neighbours(std::uint32_t part) const;
};

/// Over-segments `cloud` (base frame, merged views: the single-camera transform is off).
/// A cloud without colour is treated as uniformly grey. An empty cloud gives an empty set.
/// Throws core::InputError for resolutions that are not positive or a seed smaller than the voxel.
[[nodiscard]] PartSet extractSupervoxels(const core::PointCloud& cloud, const SupervoxelOptions& options);

}  // namespace pomeseg::perception
