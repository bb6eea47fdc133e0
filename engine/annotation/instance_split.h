/// @brief Splitting one labelled instance in two (two touching apples labelled as one) by 2-means on the points'
/// positions.
#pragma once

#include "engine/core/point_cloud.h"

#include <cstdint>
#include <vector>

namespace pomeseg::annotation {

/// Divides `points` (indices into `cloud`) into two spatial clusters: Lloyd's 2-means started
/// from the two extreme points along the principal axis. Returns the cluster that does NOT hold
/// the first point (ascending); empty when fewer than two finite points or all coincide.
/// Threading: pure.
[[nodiscard]] std::vector<std::uint32_t> splitInTwo(const core::PointCloud& cloud,
                                                    const std::vector<std::uint32_t>& points);

}  // namespace pomeseg::annotation
