/// @brief VoxelMap: accumulates clouds into a voxel grid (one point per voxel) so a map stays bounded.
#pragma once

#include "engine/core/point_cloud.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pomeseg::perception {

/// Each occupied voxel keeps the centroid and mean colour of its points, and the most frequent
/// value of each integer-valued field ("label", "view"): averaging instance ids would invent
/// instances. Fields of later clouds that the map does not have yet are ignored (and vice versa
/// they read as 0).
///
/// Threading: one writer at a time; toCloud() copies.
class VoxelMap {
 public:
  explicit VoxelMap(double voxelSize, std::vector<std::string> categoricalFields = {"label", "view"});

  void add(const core::PointCloud& cloud);
  [[nodiscard]] core::PointCloud toCloud() const;
  [[nodiscard]] std::size_t voxelCount() const { return voxels_.size(); }
  [[nodiscard]] double voxelSize() const { return voxelSize_; }
  void clear() { voxels_.clear(); }

 private:
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d colorSum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0;
    std::vector<std::unordered_map<std::int64_t, std::uint32_t>> votes;  ///< per categorical field
  };
  double voxelSize_;
  std::vector<std::string> fields_;
  bool hasColor_ = false;
  bool initialised_ = false;
  std::vector<bool> fieldPresent_;
  std::unordered_map<std::uint64_t, Voxel> voxels_;
  std::vector<std::uint64_t> order_;  ///< voxels in order of first appearance (deterministic output)
};

/// One-shot voxel down-sampling of a cloud (the map of a single cloud).
[[nodiscard]] core::PointCloud voxelDownsample(const core::PointCloud& cloud, double voxelSize);

}  // namespace pomeseg::perception
