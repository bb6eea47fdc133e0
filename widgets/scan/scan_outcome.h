/// @brief makeScanOutcome: a finished scan's map and segmentation as what the GUI shows (colourings, apples,
/// pre-labels, surfaces) — a pure function.
#pragma once

#include "engine/core/pose.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/segmentation/segmentation.h"
#include "widgets/scan/scan_updates.h"

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::widgets {

/// The outcome of a scan whose map is `result` and whose segmentation is `segmentation`: the map coloured by the
/// point-estimate objects and by each part's association entropy (the colour scale ends at the largest entropy,
/// rounded up to 0.01 bit, at least 0.05), the apples, the point estimate as pre-labels for annotation (class apple
/// with instance = the apple's id + 1 for points of its parts, background for other parts, unlabelled for points
/// in no part, each with its part's entropy), the camera frustums and each apple's surface coloured by its std.
/// `warnings` (the scan's) come first, then the segmentation's.
/// Threading: pure; called on the scan's worker.
[[nodiscard]] ScanOutcome makeScanOutcome(const perception::PipelineResult& result,
                                          const segmentation::SegmentationResult& segmentation,
                                          const std::vector<core::Pose>& cameras,
                                          const std::vector<std::string>& warnings, double seconds);

/// A finished run folder shown as a scan's outcome, with its chains' traces for the Sampler dock.
struct RunOutcome {
  ScanOutcome outcome;
  std::vector<std::vector<double>> logJointTrace;  ///< per chain, per sweep
  std::vector<std::vector<int>> componentTrace;
  int burnIn = 0;  ///< the sampler's burn-in sweeps (0: unknown)
};

/// A run folder (RUN/map.pcd with its part field, segmentation.json, apples.json, report.json's registered cameras
/// when it has views) as the outcome a scan would show: the same colourings, apples and pre-labels. Surfaces are not
/// re-read. Throws core::InputError naming the file at fault.
/// Threading: pure; call it on a worker.
[[nodiscard]] RunOutcome runOutcome(const std::filesystem::path& run);

}  // namespace pomeseg::widgets
