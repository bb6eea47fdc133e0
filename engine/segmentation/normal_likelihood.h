/// @brief normalLogRatio: how much likelier a part's measured normal is on a fruit's sphere than in the background.
#pragma once

#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observations.h"

#include <cmath>

namespace pomeseg::segmentation {

/// log of a part's normal density on a fruit with sphere `sphere` over its density in the background: on a fruit the
/// outward normal n is von Mises–Fisher about the sphere's normal u at the part's centroid, f(n) = κ e^{κ(n·u − 1)} /
/// (2π (1 − e^{−2κ})); in the background it is uniform, 1 / 4π. 0 when κ ≤ 0 (the term off: the model before it).
/// The same ratio for a normal at `cosine` = n·u to the sphere's normal.
[[nodiscard]] inline double normalLogRatioAt(double cosine, double kappa) {
  if (kappa <= 0.0) {
    return 0.0;
  }
  return std::log(2.0 * kappa) - std::log1p(-std::exp(-2.0 * kappa)) + kappa * (cosine - 1.0);
}

[[nodiscard]] inline double normalLogRatio(const PartObservation& part, const Sphere& sphere, double kappa) {
  if (kappa <= 0.0) {
    return 0.0;
  }
  const Eigen::Vector3d out = part.centroid - sphere.centre;
  const double length = out.norm();
  return normalLogRatioAt(length > 1e-12 ? part.normal.dot(out) / length : -1.0, kappa);
}

}  // namespace pomeseg::segmentation
