#include "engine/perception/outlier_filter.h"

#include "engine/perception/point_search.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::perception {

std::vector<std::size_t> statisticalOutlierIndices(const core::PointCloud& cloud, const OutlierOptions& options) {
  // PCL's StatisticalOutlierRemoval statistic (mean distance to the k nearest neighbours, kept
  // within mean + factor * stddev over the cloud), with the neighbour searches on all cores.
  std::vector<std::size_t> kept;
  if (!options.enabled || cloud.size() <= static_cast<std::size_t>(std::max(1, options.neighbours))) {
    kept.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      kept[i] = i;
    }
    return kept;
  }
  const PointSearch search(cloud.points);
  std::vector<double> meanDistance(cloud.size(), -1.0);
  parallelFor(cloud.size(), 0, [&](std::size_t begin, std::size_t end, int /*worker*/) {
    std::vector<std::uint32_t> idx;
    std::vector<float> d2;
    for (std::size_t i = begin; i < end; ++i) {
      search.kNearest(cloud.points[i], options.neighbours + 1, idx, d2);  // the first is the point itself
      if (d2.size() < 2) {
        continue;
      }
      double sum = 0.0;
      for (std::size_t k = 1; k < d2.size(); ++k) {
        sum += std::sqrt(static_cast<double>(d2[k]));
      }
      meanDistance[i] = sum / static_cast<double>(d2.size() - 1);
    }
  });
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  for (const double d : meanDistance) {
    if (d >= 0.0) {
      sum += d;
      sum2 += d * d;
      ++n;
    }
  }
  if (n < 2) {
    return kept;
  }
  const double mean = sum / static_cast<double>(n);
  const double stddev = std::sqrt(std::max(0.0, (sum2 - sum * mean) / static_cast<double>(n - 1)));
  const double limit = mean + options.stddevFactor * stddev;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (meanDistance[i] >= 0.0 && meanDistance[i] <= limit) {
      kept.push_back(i);
    }
  }
  return kept;
}

std::vector<std::size_t> rangeCropIndices(const core::PointCloud& cloud, const core::Pose& camera, double minDepth,
                                          double maxDepth) {
  const Eigen::Vector3f axis = camera.linear().col(2).cast<float>();
  const Eigen::Vector3f origin = camera.translation().cast<float>();
  std::vector<std::size_t> kept;
  kept.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float z = (cloud.points[i] - origin).dot(axis);
    if (z >= minDepth && z <= maxDepth) {
      kept.push_back(i);
    }
  }
  return kept;
}

std::vector<std::size_t> boxCropIndices(const core::PointCloud& cloud, const Eigen::Vector3f& lo,
                                        const Eigen::Vector3f& hi) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if ((cloud.points[i].array() >= lo.array()).all() && (cloud.points[i].array() <= hi.array()).all()) {
      kept.push_back(i);
    }
  }
  return kept;
}

}  // namespace pomeseg::perception
