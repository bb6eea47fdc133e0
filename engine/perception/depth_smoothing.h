/// @brief Edge-preserving depth smoothing of one view (a bilateral filter, as RealSense's spatial filter does) for
/// cameras whose depth noise at the working distance is several millimetres.
#pragma once

#include "engine/core/image.h"

namespace pomeseg::perception {

struct DepthSmoothingOptions {
  double rangeSigma = 0.0;    ///< m: depths further apart than a few of these do not mix (0: smoothing off)
  double spatialSigma = 1.5;  ///< px
};

/// The depth image (raw units, 0 = no depth) smoothed by OpenCV's bilateral filter (5 × 5 px): no-depth pixels stay
/// no-depth and never leak into their neighbours; depth across a jump larger than a few rangeSigma is kept apart.
/// Returns `raw` unchanged when rangeSigma is 0.
[[nodiscard]] core::ImageU16 smoothDepth(const core::ImageU16& raw, double depthScale,
                                         const DepthSmoothingOptions& options);

}  // namespace pomeseg::perception
