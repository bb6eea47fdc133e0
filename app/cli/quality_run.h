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
  std::string selection = "farthest";  ///< farthest | information | pattern | row
  std::string cameraProfile;           ///< "" = the SR300; pattern and row scans simulate any profile
  double standoffMin = 1.2;            ///< row scans: the camera stands this far from the canopy (m), drawn ...
  double standoffMax = 1.6;            ///< ... uniformly in [min, max] per seed
  int sweeps = 0;                      ///< 0: the run configuration's
  int chains = 0;
  std::vector<std::string> idealEffects;  ///< realism effects turned off (--ideal)
  std::string configFile;  ///< a run configuration over the camera's defaults (--config); "" = the defaults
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
  std::string cameraProfile;  ///< the simulated camera ("sr300" unless chosen)
  double standoff = 0.0;      ///< row scans: the camera's distance to the canopy (m); 0 otherwise
  double scanSeconds = 0.0;   ///< scanning and mapping
  std::vector<MethodScore> methods;
};

/// Scans the scene for `seed`, maps it, segments the map with both methods and scores them (visible fractions from
/// the true camera poses, as `simulate` writes them). Throws core::InputError (bad scene, unreachable views).
[[nodiscard]] QualityRun runQualityScene(const QualityRunOptions& options);

}  // namespace pomeseg::cli
