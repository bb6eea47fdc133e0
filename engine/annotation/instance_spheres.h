/// @brief Sphere fits of labelled instances: apples.json from annotated (or exported) labels.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <vector>

namespace pomeseg::annotation {

struct InstanceSphere {
  std::uint16_t instance = 0;
  std::uint16_t classId = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreStd = Eigen::Vector3d::Zero();  ///< from the fit's residuals
  double radius = 0.0;
  double radiusStd = 0.0;
  std::size_t points = 0;
  double rms = 0.0;  ///< m, of the points' distances to the sphere
};

/// One least-squares sphere (the algebraic fit) per instance of a "things" class with at least
/// `minPoints` finite points, ordered by instance id. Instances that are not sphere-like (too
/// few points, a degenerate fit) are left out.
[[nodiscard]] std::vector<InstanceSphere> fitInstanceSpheres(const core::PointCloud& cloud,
                                                             const core::PointLabels& labels,
                                                             const core::ClassTable& table, std::size_t minPoints = 10);

/// apples.json (frame, units, apples [{id, center, center_std, radius, radius_ci, n_parts,
/// probability, n_points, rms_m}]) of the spheres of class "apple": ids are the instance ids,
/// probability 1, n_parts 0 (labels have no parts), radius_ci the 90 % interval of the fit.
[[nodiscard]] nlohmann::json applesJsonFromSpheres(const std::vector<InstanceSphere>& spheres,
                                                   const core::ClassTable& table, const std::string& frame = "base");

}  // namespace pomeseg::annotation
