/// @brief VoxelMap: accumulates clouds into a voxel grid (one point per voxel) so a map stays bounded.
#pragma once

#include "engine/core/point_cloud.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pomeseg::perception {

/// Each occupied voxel keeps the centroid and mean colour of its points (grey where no point had
/// a colour; the output has colour when any input had), and the most frequent value of each
/// integer-valued field ("label", "view"): averaging instance ids would invent instances. The
/// majority is tracked with four candidates per voxel (Misra–Gries), exact whenever a voxel holds
/// at most four distinct values. Fields the first cloud lacks are not kept.
///
/// Threading: one writer at a time; toCloud() copies.
class VoxelMap {
 public:
  explicit VoxelMap(double voxelSize, std::vector<std::string> categoricalFields = {"label", "view"});

  void add(const core::PointCloud& cloud);
  [[nodiscard]] core::PointCloud toCloud() const;
  [[nodiscard]] std::size_t voxelCount() const { return voxels_.size(); }
  [[nodiscard]] double voxelSize() const { return voxelSize_; }
  void clear();

 private:
  static constexpr int kCandidates = 4;
  struct Vote {
    std::int64_t value = 0;
    std::uint32_t count = 0;
  };
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3f colorSum = Eigen::Vector3f::Zero();
    std::uint32_t count = 0;
    std::uint32_t colorCount = 0;
  };
  double voxelSize_;
  std::vector<std::string> fields_;
  std::vector<std::string> kept_;  ///< fields present in the first cloud
  bool initialised_ = false;
  bool anyColor_ = false;
  /// Open addressing (linear probing, power-of-two capacity, at most half full): voxel key ->
  /// slot. Several times faster than std::unordered_map here (no node per voxel).
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> slots_;
  std::uint32_t findOrInsert(std::uint64_t key);
  std::vector<Voxel> voxels_;  ///< in order of first appearance
  std::vector<Vote> votes_;    ///< slot * kept * kCandidates
};

/// One-shot voxel down-sampling of a cloud (the map of a single cloud).
[[nodiscard]] core::PointCloud voxelDownsample(const core::PointCloud& cloud, double voxelSize);

}  // namespace pomeseg::perception
