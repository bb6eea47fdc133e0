/// @brief PlanningScene: what the arm must not hit — fixed obstacles (trellis, floor) and the canopy seen in the map.
#pragma once

#include "engine/core/point_cloud.h"

#include <Eigen/Geometry>

#include <vector>

namespace pomeseg::planning {

/// A solid primitive in `base`.
struct Obstacle {
  enum class Kind { Box, Capsule, Sphere };
  Kind kind = Kind::Box;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< box: centre and orientation
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box: full edge lengths
  Eigen::Vector3d a = Eigen::Vector3d::Zero();             ///< capsule: segment a..b; sphere: centre
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;

  [[nodiscard]] static Obstacle box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                                    const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
  [[nodiscard]] static Obstacle capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
  [[nodiscard]] static Obstacle sphere(const Eigen::Vector3d& centre, double radius);
  /// Signed distance from x (negative inside).
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& x) const;
};

/// Threading: a plain value; share as const.
struct PlanningScene {
  std::vector<Obstacle> obstacles;
  double floorZ = -0.92;  ///< the floor under the pedestal (base is ~0.92 m above it)
  /// Occupied voxel centres of the canopy (leaves, branches, fruit as seen so far), `canopyVoxel` wide.
  std::vector<Eigen::Vector3f> canopy;
  double canopyVoxel = 0.03;

  /// Adds the points of `map` as occupied voxels of `voxel` metres (deduplicated), skipping
  /// points within `keepOut` of the robot's base axis (the arm's own points, sensor spray).
  void addCanopy(const core::PointCloud& map, double voxel = 0.03, double keepOut = 0.25);
  /// Smallest signed distance from x to any obstacle, the floor or a canopy voxel (a box).
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& x) const;
};

}  // namespace pomeseg::planning
