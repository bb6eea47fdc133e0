/// @brief ShapePrior: the prior over one fruit's sphere (radius, centre) of the DP-GPIS model, and its log density.
#pragma once

#include "engine/segmentation/gpis_model.h"

#include <Eigen/Geometry>

#include <memory>

namespace pomeseg::segmentation {

class FreeSpaceMap;

/// r ~ N(r₀, σ_r²) truncated to [minRadius, maxRadius] (GpisModel), the centre uniform over a region of volume
/// `centreVolume` m³ (the space the scan covers). docs/segmentation.md, "The model".
struct ShapePrior {
  GpisModel model;
  double centreVolume = 1.0;
  /// Where a centre may be, when stated (empty, the default: not tested — fruit are where the parts are, and
  /// centreVolume only normalises). The sphere moves reject a centre outside a stated region.
  Eigen::AlignedBox3d centreRegion;
  /// Free-space evidence, when the run has the map before the colour filter and the term is on (FreeSpaceTerm): a
  /// factor of each fruit's likelihood that the sphere moves target with the GP marginal. Null: no such factor.
  std::shared_ptr<const FreeSpaceMap> freeSpace;

  [[nodiscard]] bool centreAllowed(const Eigen::Vector3d& centre) const {
    return centreRegion.isEmpty() || centreRegion.contains(centre);
  }

  /// log p(r) (normalised over the truncation); −∞ outside [minRadius, maxRadius].
  [[nodiscard]] double logRadius(double radius) const;
  /// log p(c) = −log V inside the region (the region itself is not tested: fruit are where the parts are).
  [[nodiscard]] double logCentre() const;
  [[nodiscard]] double logDensity(const Sphere& sphere) const { return logRadius(sphere.radius) + logCentre(); }
  /// log of the free-space factor of a sphere (0 without a map).
  [[nodiscard]] double logFreeSpace(const Sphere& sphere) const;
};

}  // namespace pomeseg::segmentation
