/// @brief Review queue: the segmentation's objects and parts ordered from the highest association entropy down.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pomeseg::annotation {

/// One thing to look at: an object (an instance of the suggested labels) or a part (supervoxel).
struct ReviewItem {
  enum class Kind { Object, Part };
  Kind kind = Kind::Object;
  std::int32_t id = 0;                ///< the instance id (Object) or part id (Part)
  std::uint16_t classId = 0;          ///< the suggested class of its points (the most common)
  std::vector<std::uint32_t> points;  ///< ascending
  double entropy = 0.0;               ///< bits: the mean over its points (Object), the part's (Part)
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
};

/// The suggested objects (instances ≠ 0 of `suggestions`), highest mean entropy first (ties:
/// lower id first). Entropy counts as 0 when `suggestions` has none.
[[nodiscard]] std::vector<ReviewItem> reviewObjects(const core::PointCloud& cloud,
                                                    const core::PointLabels& suggestions);

/// The parts of `pointPart` whose entropy (from `suggestions.entropy`: every point of a part
/// carries its part's) is at least `minEntropy` bits, highest first.
[[nodiscard]] std::vector<ReviewItem> reviewParts(const core::PointCloud& cloud, const core::PointLabels& suggestions,
                                                  const std::vector<std::int32_t>& pointPart, double minEntropy = 0.0);

}  // namespace pomeseg::annotation
