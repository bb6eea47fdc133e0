/// @brief Apples found vs number of views for each next-view rule: the active scans behind `bench views` and
/// `experiment fig4`.
#pragma once

#include "engine/core/progress.h"
#include "engine/eval/detection_metrics.h"

#include <functional>
#include <string>
#include <vector>

namespace pomeseg::cli {

struct ViewExperimentOptions {
  std::vector<std::string> presets{"trellis-demo"};  ///< preset names or scene files (sim::loadScene)
  std::vector<std::string> scenes;                   ///< --scenes FILE...: joined to `presets` before running
  std::vector<std::string> selections{"farthest", "information"};
  int views = 6;
  int seeds = 3;
  int sweeps = 60;
};

/// One active scan: detections after its first 1..views views (every apple counts, hidden ones too).
struct ViewExperimentRun {
  std::string preset;
  std::string selection;
  int seed = 0;
  std::size_t apples = 0;
  std::vector<eval::DetectionMetrics> byViews;
};

/// Runs presets × selections × seeds 1..N active scans, calling `onRun` after each.
void runViewExperiment(const ViewExperimentOptions& options, const core::Progress& progress,
                       const std::function<void(const ViewExperimentRun&)>& onRun);

}  // namespace pomeseg::cli
