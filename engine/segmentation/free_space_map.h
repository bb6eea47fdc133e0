/// @brief FreeSpaceMap: per camera, the nearest return in every direction — the free-space term of the sphere moves.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/segmentation/free_space.h"
#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observations.h"

#include <Eigen/Core>

#include <vector>

namespace pomeseg::segmentation {

/// How the sphere moves weigh rays that passed through a sphere (docs/segmentation.md, "Free space in the sphere
/// moves"). A ray through a fruit ends on its near surface unless the sensor erred (probability `passProbability`);
/// the rays through one silhouette are far from independent (a gap in the leaves opens many at once), so the evidence
/// of a sphere counts as at most `independentRays` rays: log-likelihood = min(rays, independentRays) · (seen-through
/// share) · log passProbability.
struct FreeSpaceTerm {
  /// 1: the term is off. 0.2: chosen on tuning seeds 1–6 of trellis-demo and trellis-dense (3 views) against 0.05 and
  /// off — diameter bias +2.6 / +3.3 mm off, −0.6 / −1.5 mm at 0.05, −0.2 / −0.6 mm at 0.2 (docs/segmentation.md).
  double passProbability = 0.2;
  double independentRays = 25.0;
  double coreFraction = 0.95;  ///< of the silhouette's angular radius (the post-filter uses 0.7)
  double margin = 0.01;        ///< m beyond the near surface before a ray counts as seen through
  double cellTangent = 0.004;  ///< direction grid pitch (tangent of the angle: 0.23°, 2 mm at 0.5 m)
  [[nodiscard]] bool enabled() const { return passProbability < 1.0; }
};

/// Per camera an image of directions (a gnomonic grid around the mean direction of that camera's points) holding the
/// nearest range seen in each cell. Built once per segmentation from the map before the colour filter; evidence() is
/// a look-up over the cells of a sphere's silhouette, at most about 16 × 16 of them per camera (a stride on near
/// spheres), so a sphere move pays O(cameras · 256) instead of a pass over the cloud.
/// Threading: immutable after construction; the chains share it.
class FreeSpaceMap {
 public:
  FreeSpaceMap(const core::PointCloud& seen, const SensorViewpoints& viewpoints, const FreeSpaceTerm& term);

  /// Cells with a return inside the core of the sphere's silhouette, and of them those whose nearest return lies more
  /// than the margin beyond the sphere's near surface.
  [[nodiscard]] FreeSpaceEvidence evidence(const Sphere& sphere) const;
  /// The term's log-likelihood of the sphere (≤ 0).
  [[nodiscard]] double logLikelihood(const Sphere& sphere) const;
  [[nodiscard]] std::size_t cameraCount() const { return cameras_.size(); }
  [[nodiscard]] const FreeSpaceTerm& term() const { return term_; }

 private:
  struct Camera {
    Eigen::Vector3d centre;
    Eigen::Vector3d axis;
    Eigen::Vector3d right;
    Eigen::Vector3d up;
    double u0 = 0.0;  ///< tangent-plane coordinates of cell (0, 0)'s corner
    double v0 = 0.0;
    double pitch = 0.0;  ///< cell size in tangent units
    int width = 0;
    int height = 0;
    std::vector<float> nearest;  ///< per cell, the nearest range (m); +∞ where nothing returned
  };
  void accumulate(const Camera& camera, const Sphere& sphere, FreeSpaceEvidence& out) const;

  FreeSpaceTerm term_;
  std::vector<Camera> cameras_;
};

}  // namespace pomeseg::segmentation
