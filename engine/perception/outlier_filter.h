/// @brief Geometric filters: range crop (camera frame), box crop, statistical outlier removal (PCL).
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"

#include <Eigen/Core>

#include <vector>

namespace pomeseg::perception {

struct OutlierOptions {
  bool enabled = true;
  int neighbours = 12;        ///< k of the mean-distance statistic
  double stddevFactor = 1.5;  ///< points farther than mean + factor·σ of the mean distances go
};

/// Indices kept by PCL's StatisticalOutlierRemoval (k nearest neighbours). Disabled, or fewer
/// points than neighbours + 1: every index.
[[nodiscard]] std::vector<std::size_t> statisticalOutlierIndices(const core::PointCloud& cloud,
                                                                 const OutlierOptions& options);

/// Indices of points whose distance along the camera's optical axis is within [minDepth, maxDepth];
/// `camera` is the camera optical frame in the cloud's frame.
[[nodiscard]] std::vector<std::size_t> rangeCropIndices(const core::PointCloud& cloud, const core::Pose& camera,
                                                        double minDepth, double maxDepth);

/// Indices of points inside the axis-aligned box [lo, hi].
[[nodiscard]] std::vector<std::size_t> boxCropIndices(const core::PointCloud& cloud, const Eigen::Vector3f& lo,
                                                      const Eigen::Vector3f& hi);

}  // namespace pomeseg::perception
