#include "engine/segmentation/baseline.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace pomeseg::segmentation {

std::vector<BaselineSphere> baselineSpheres(const core::PointCloud& map, const BaselineOptions& options) {
  std::vector<BaselineSphere> out;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : map.points) {
    if (p.allFinite()) {
      pcl::PointXYZ q;
      q.getVector3fMap() = p;
      cloud->push_back(q);
    }
  }
  if (cloud->size() < static_cast<std::size_t>(options.minClusterPoints)) {
    return out;
  }
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(options.clusterTolerance);
  extraction.setMinClusterSize(options.minClusterPoints);
  extraction.setMaxClusterSize(static_cast<int>(cloud->size()));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    auto remaining = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const int i : clusters[c].indices) {
      remaining->push_back((*cloud)[static_cast<std::size_t>(i)]);
    }
    for (int s = 0;
         s < options.maxSpheresPerCluster && remaining->size() >= static_cast<std::size_t>(options.minSpherePoints);
         ++s) {
      pcl::SACSegmentation<pcl::PointXYZ> sac;
      sac.setModelType(pcl::SACMODEL_SPHERE);
      sac.setMethodType(pcl::SAC_RANSAC);
      sac.setDistanceThreshold(options.inlierDistance);
      sac.setRadiusLimits(options.minRadius, options.maxRadius);
      sac.setMaxIterations(options.ransacIterations);
      sac.setInputCloud(remaining);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      sac.segment(inliers, coefficients);
      if (inliers.indices.size() < static_cast<std::size_t>(options.minSpherePoints) ||
          coefficients.values.size() < 4) {
        break;
      }
      BaselineSphere b;
      b.sphere.centre = Eigen::Vector3d(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
      b.sphere.radius = coefficients.values[3];
      b.inliers = inliers.indices.size();
      b.cluster = c;
      out.push_back(b);
      pcl::ExtractIndices<pcl::PointXYZ> extract;
      extract.setInputCloud(remaining);
      extract.setIndices(std::make_shared<pcl::PointIndices>(inliers));
      extract.setNegative(true);
      auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      extract.filter(*rest);
      remaining = rest;
    }
  }
  return out;
}

}  // namespace pomeseg::segmentation
