/// @brief Fill selections: a point's supervoxel, and the connected region of points around it with the same label.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace pomeseg::perception {
class PointSearch;
}

namespace pomeseg::annotation {

/// Each point's supervoxel (part) id, −1 for none: the cloud's "part" field when it has one (a
/// run's map), otherwise nullopt (call supervoxelsOf to compute them).
[[nodiscard]] std::optional<std::vector<std::int32_t>> partsField(const core::PointCloud& cloud);

/// VCCS supervoxels of the cloud with the perception stage's default resolutions (4 mm voxels,
/// 25 mm seeds): per point its part id or −1.
[[nodiscard]] std::vector<std::int32_t> supervoxelsOf(const core::PointCloud& cloud);

/// The points (ascending) in the same part as `seed`; just the seed when it is in none.
[[nodiscard]] std::vector<std::uint32_t> partRegion(const std::vector<std::int32_t>& pointPart, std::uint32_t seed);

struct RegionFillOptions {
  float radius = 0.006F;  ///< m: points closer than this are connected
  bool sameLabel = true;  ///< grow only through points with the seed's class and instance
  std::size_t maxPoints = 2'000'000;
};

/// Flood fill over the cloud's finite points: the points connected to `seed` through steps of at
/// most `radius`. Built once per cloud geometry (a kd-tree); fill() is then proportional to the
/// region.
///
/// Threading: immutable after construction; fill() may run on any thread.
class RegionFiller {
 public:
  explicit RegionFiller(const core::PointCloud& cloud);
  ~RegionFiller();
  RegionFiller(const RegionFiller&) = delete;
  RegionFiller& operator=(const RegionFiller&) = delete;

  /// The region (ascending) of `seed`; `labels` (same size as the cloud) restrict the growth
  /// when options.sameLabel. Empty when the seed is out of range or not finite.
  [[nodiscard]] std::vector<std::uint32_t> fill(std::uint32_t seed, const core::PointLabels& labels,
                                                const RegionFillOptions& options = {}) const;

 private:
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<perception::PointSearch> search_;
};

}  // namespace pomeseg::annotation
