/// @brief DistanceField: a signed-distance grid of the planning scene, with gradients, for the trajectory optimisers.
#pragma once

#include "engine/planning/planning_scene.h"

#include <Eigen/Core>

#include <vector>

namespace pomeseg::planning {

struct DistanceFieldOptions {
  Eigen::Vector3d min{-0.6, -1.2, -0.95};  ///< m, in base: the arm's reach and some margin
  Eigen::Vector3d max{1.5, 1.2, 1.4};
  double resolution = 0.025;  ///< m per cell
  double maxDistance = 0.5;   ///< distances are clamped here (beyond, nothing matters)
};

/// Distance to the nearest obstacle (primitives exactly, canopy voxels by a Euclidean distance
/// transform), sampled at cell centres; queries interpolate trilinearly. Points outside the grid
/// get the distance at the nearest cell plus how far they are outside it.
///
/// Threading: immutable after construction; share as const between planner threads.
class DistanceField {
 public:
  explicit DistanceField(const PlanningScene& scene, DistanceFieldOptions options = {});

  /// Signed distance (m) at x and, if asked, its gradient.
  [[nodiscard]] double distance(const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr) const;
  [[nodiscard]] const DistanceFieldOptions& options() const { return options_; }
  [[nodiscard]] Eigen::Vector3i dimensions() const { return dims_; }
  /// Milliseconds spent building the grid.
  [[nodiscard]] double buildMs() const { return buildMs_; }

 private:
  [[nodiscard]] float cell(int i, int j, int k) const {
    return values_[(static_cast<std::size_t>(k) * dims_.y() + j) * dims_.x() + i];
  }
  DistanceFieldOptions options_;
  Eigen::Vector3i dims_;
  std::vector<float> values_;
  double buildMs_ = 0.0;
};

}  // namespace pomeseg::planning
