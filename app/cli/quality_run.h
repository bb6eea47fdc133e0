/// @brief One scene of the quality benchmark: scanned (actively or on the fixed pattern), segmented by DP-GPIS and by
/// the baseline on the same map, each scored against the scene's truth.
#pragma once

#include "engine/eval/detection_metrics.h"
#include "engine/eval/part_metrics.h"

#include <optional>
#include <string>
#include <vector>

namespace pomeseg::cli {

struct QualityRunOptions {
  std::string scene = "trellis-demo";  ///< a preset's name or a scene file
  std::uint64_t seed = 1000;
  int views = 5;
  std::string selection = "farthest";  ///< farthest | information | pattern
  int sweeps = 0;                      ///< 0: the run configuration's
  int chains = 0;
  std::vector<std::string> idealEffects;  ///< realism effects turned off (--ideal)
};

/// One method's result on one scene.
struct MethodScore {
  std::string method;  ///< "dp-gpis" or "baseline"
  eval::DetectionMetrics detection;
  std::optional<eval::PartAssociationMetrics> parts;  ///< DP-GPIS: how well entropy flags wrong associations
  double seconds = 0.0;                               ///< segmentation time
};

struct QualityRun {
  std::string scene;  ///< its label (a preset's name or a file's stem)
  std::uint64_t seed = 0;
  std::size_t apples = 0;
  double scanSeconds = 0.0;  ///< scanning and mapping
  std::vector<MethodScore> methods;
};

/// Scans the scene for `seed`, maps it, segments the map with both methods and scores them (visible fractions from
/// the true camera poses, as `simulate` writes them). Throws core::InputError (bad scene, unreachable views).
[[nodiscard]] QualityRun runQualityScene(const QualityRunOptions& options);

}  // namespace pomeseg::cli
