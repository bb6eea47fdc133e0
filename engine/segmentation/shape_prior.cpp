#include "engine/segmentation/shape_prior.h"

#include "engine/segmentation/free_space_map.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace pomeseg::segmentation {

double ShapePrior::logRadius(double radius) const {
  if (!(radius >= model.minRadius && radius <= model.maxRadius)) {
    return -std::numeric_limits<double>::infinity();
  }
  const double s = model.radiusPriorSigma;
  const auto cdf = [&](double x) { return 0.5 * std::erfc(-(x - model.radiusPrior) / (s * std::numbers::sqrt2)); };
  const double mass = cdf(model.maxRadius) - cdf(model.minRadius);
  const double z = (radius - model.radiusPrior) / s;
  return -0.5 * z * z - std::log(s * std::sqrt(2.0 * std::numbers::pi) * mass);
}

double ShapePrior::logCentre() const {
  return -std::log(centreVolume);
}

double ShapePrior::logFreeSpace(const Sphere& sphere) const {
  return freeSpace ? freeSpace->logLikelihood(sphere) : 0.0;
}

}  // namespace pomeseg::segmentation
