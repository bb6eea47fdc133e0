// Wraps pcl::SupervoxelClustering<PointXYZRGBA> (instantiated in libpcl_segmentation).
#include "engine/perception/supervoxels.h"

#include "engine/core/error.h"

#include <pcl/point_types.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <map>
#include <set>

namespace pomeseg::perception {

std::vector<std::uint32_t> PartSet::neighbours(std::uint32_t part) const {
  std::vector<std::uint32_t> out;
  for (const auto& [a, b] : adjacency) {
    if (a == part) {
      out.push_back(b);
    } else if (b == part) {
      out.push_back(a);
    }
  }
  return out;
}

PartSet extractSupervoxels(const core::PointCloud& cloud, const SupervoxelOptions& options) {
  if (!(options.voxelResolution > 0.0) || !(options.seedResolution > 0.0)) {
    throw core::InputError("supervoxels", "voxel and seed resolution must be positive (got " +
                                              std::to_string(options.voxelResolution) + ", " +
                                              std::to_string(options.seedResolution) + ")");
  }
  if (options.seedResolution < options.voxelResolution) {
    throw core::InputError("supervoxels", "the seed resolution must not be smaller than the voxel resolution");
  }
  PartSet set;
  set.options = options;
  set.pointPart.assign(cloud.size(), -1);
  if (cloud.empty()) {
    return set;
  }
  using PointT = pcl::PointXYZRGBA;
  auto input = std::make_shared<pcl::PointCloud<PointT>>();
  input->points.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = input->points[i];
    p.getVector3fMap() = cloud.points[i];
    const core::Rgb8 c = cloud.hasColors() ? cloud.colors[i] : core::Rgb8{128, 128, 128};
    p.r = c.r;
    p.g = c.g;
    p.b = c.b;
    p.a = 255;
  }
  input->width = static_cast<std::uint32_t>(cloud.size());
  input->height = 1;
  input->is_dense = true;

  pcl::SupervoxelClustering<PointT> vccs(static_cast<float>(options.voxelResolution),
                                         static_cast<float>(options.seedResolution));
  vccs.setUseSingleCameraTransform(false);
  vccs.setInputCloud(input);
  vccs.setColorImportance(static_cast<float>(options.colorImportance));
  vccs.setSpatialImportance(static_cast<float>(options.spatialImportance));
  vccs.setNormalImportance(static_cast<float>(options.normalImportance));
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> clusters;
  vccs.extract(clusters);
  if (options.refineIterations > 0) {
    vccs.refineSupervoxels(options.refineIterations, clusters);
  }
  const auto labelled = vccs.getLabeledCloud();  // per input point, label 0 = none

  // Members per PCL label, in input order.
  std::map<std::uint32_t, std::vector<std::uint32_t>> members;
  for (std::size_t i = 0; i < labelled->size() && i < cloud.size(); ++i) {
    const std::uint32_t label = labelled->points[i].label;
    if (label != 0 && clusters.count(label) != 0) {
      members[label].push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::map<std::uint32_t, std::uint32_t> idOf;
  for (const auto& [label, sv] : clusters) {
    const auto it = members.find(label);
    if (it == members.end() || it->second.size() < std::max<std::size_t>(1, options.minPoints)) {
      continue;
    }
    Part part;
    part.id = static_cast<std::uint32_t>(set.parts.size());
    part.centroid = sv->centroid_.getVector3fMap();
    Eigen::Vector3f n = sv->normal_.getNormalVector3fMap();
    part.normal = n.allFinite() && n.norm() > 1e-6F ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
    Eigen::Vector3d colour = Eigen::Vector3d::Zero();
    for (const std::uint32_t i : it->second) {
      const core::Rgb8 c = cloud.hasColors() ? cloud.colors[i] : core::Rgb8{128, 128, 128};
      colour += Eigen::Vector3d(c.r, c.g, c.b);
    }
    colour /= static_cast<double>(it->second.size());
    part.meanColor = {static_cast<std::uint8_t>(std::lround(colour.x())),
                      static_cast<std::uint8_t>(std::lround(colour.y())),
                      static_cast<std::uint8_t>(std::lround(colour.z()))};
    part.points = it->second;
    for (const auto& v : sv->voxels_->points) {
      part.voxels.push_back(v.getVector3fMap());
    }
    for (const std::uint32_t i : part.points) {
      set.pointPart[i] = static_cast<std::int32_t>(part.id);
    }
    idOf[label] = part.id;
    set.parts.push_back(std::move(part));
  }
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  vccs.getSupervoxelAdjacency(adjacency);
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& [a, b] : adjacency) {
    const auto ia = idOf.find(a);
    const auto ib = idOf.find(b);
    if (ia != idOf.end() && ib != idOf.end() && ia->second != ib->second) {
      edges.insert({std::min(ia->second, ib->second), std::max(ia->second, ib->second)});
    }
  }
  set.adjacency.assign(edges.begin(), edges.end());
  return set;
}

}  // namespace pomeseg::perception
