/// @brief Free-space evidence against a fruit: how much of its sphere the cameras saw through.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observations.h"

#include <map>
#include <vector>

namespace pomeseg::segmentation {

/// The test of a sphere against what the cameras saw. Rays from a camera through the core of the sphere's silhouette
/// (within `coreFraction` of its angular radius: the rim is where noise and a few millimetres of size error decide)
/// that ended more than `margin` beyond the sphere's near surface passed through where the fruit would be.
struct FreeSpaceOptions {
  double margin = 0.02;       ///< m beyond the near surface (several σ of a 1–2 m camera, plus a size error)
  double coreFraction = 0.7;  ///< of the silhouette's angular radius
  /// Share of core rays seen through above which a fruit is not reported (1: off). 0.25: on tuning seeds 1–4 of
  /// trellis-demo and trellis-dense (3 SR300 views) and an Azure Kinect 1080p row frame (seed 1), true apples were
  /// seen through at most 0.18 (all but one at ≤ 0.01), the sampler's false ones (leaf piles) mostly at 0.5–1.
  double maxSeenThrough = 0.25;
  int minRays = 20;                ///< fewer core rays than this: no verdict (the fruit is kept)
  std::size_t maxPoints = 200000;  ///< the cloud is strided down to about this many points
};

/// What the rays through one sphere's silhouette core say.
struct FreeSpaceEvidence {
  int rays = 0;         ///< points of the cloud on rays through the core
  int seenThrough = 0;  ///< of them, beyond the near surface by more than the margin
  [[nodiscard]] double fraction() const { return rays > 0 ? static_cast<double>(seenThrough) / rays : 0.0; }
};

/// The cloud's finite points (every `stride`-th) by the camera that took them: the "view" field's camera, or −1 (the
/// fallback viewpoint) where a point has no known view.
[[nodiscard]] std::map<int, std::vector<Eigen::Vector3d>> pointsByCamera(const core::PointCloud& cloud,
                                                                         const SensorViewpoints& viewpoints,
                                                                         std::size_t stride = 1);

/// Free-space evidence of every sphere against `seen` (the registered map before the colour filter: leaves and what
/// lies behind them block or pass rays too), each point's camera from its "view" field (or the fallback).
/// Cost: one pass over the strided cloud per sphere.
[[nodiscard]] std::vector<FreeSpaceEvidence> freeSpaceEvidence(const std::vector<Sphere>& spheres,
                                                               const core::PointCloud& seen,
                                                               const SensorViewpoints& viewpoints,
                                                               const FreeSpaceOptions& options);

}  // namespace pomeseg::segmentation
