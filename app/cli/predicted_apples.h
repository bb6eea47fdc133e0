/// @brief predictedApples: a segmentation's apples as the evaluation scores them (with DP-GPIS's credible intervals).
#pragma once

#include "engine/eval/detection_metrics.h"
#include "engine/segmentation/segmentation.h"

#include <vector>

namespace pomeseg::cli {

[[nodiscard]] inline std::vector<eval::PredictedApple> predictedApples(const segmentation::SegmentationResult& r) {
  std::vector<eval::PredictedApple> out;
  for (const auto& a : r.apples) {
    eval::PredictedApple p;
    p.id = a.id;
    p.centre = a.centre;
    p.radius = a.radius;
    p.probability = a.probability;
    if (r.method == "dp-gpis") {
      p.intervals = eval::AppleIntervals{a.radiusLow, a.radiusHigh, a.radiusQ25, a.radiusQ75,
                                         a.centreLow, a.centreHigh, a.centreQ25, a.centreQ75};
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace pomeseg::cli
