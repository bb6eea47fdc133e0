/// @brief The baseline (Nguyen et al. 2016): Euclidean clustering of the colour-filtered map, then RANSAC spheres.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/segmentation/gpis_model.h"

#include <vector>

namespace pomeseg::segmentation {

struct BaselineOptions {
  double clusterTolerance = 0.006;  ///< m between neighbours of one cluster
  int minClusterPoints = 60;
  double inlierDistance = 0.004;  ///< m from the sphere
  double minRadius = 0.025;
  double maxRadius = 0.06;
  int minSpherePoints = 60;      ///< inliers a sphere needs
  int maxSpheresPerCluster = 6;  ///< touching apples: extract spheres one by one
  int ransacIterations = 1000;
};

struct BaselineSphere {
  Sphere sphere;
  std::size_t inliers = 0;
  std::size_t cluster = 0;
};

/// PCL EuclideanClusterExtraction, then per cluster PCL SACSegmentation (SACMODEL_SPHERE, RANSAC)
/// repeatedly on the points not yet explained, while a sphere gathers enough inliers.
[[nodiscard]] std::vector<BaselineSphere> baselineSpheres(const core::PointCloud& filteredMap,
                                                          const BaselineOptions& options);

}  // namespace pomeseg::segmentation
