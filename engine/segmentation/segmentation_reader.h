/// @brief readSegmentation: a finished run's apples.json and segmentation.json read back (what writeSegmentation
/// wrote): the apples with their intervals, each part's entropy and point-estimate object, the chains' traces.
#pragma once

#include "engine/segmentation/segmentation.h"

#include <filesystem>

namespace pomeseg::segmentation {

/// The parts of a SegmentationResult a run folder keeps: method, apples (with part lists and intervals),
/// posterior.entropy / object / cluster / backgroundProbability per part, run.logJointTrace / componentTrace and
/// sweepsDone, config.sampler.burnIn, and the sampling time (the rest of config stays the default). Observations,
/// samples and surfaces are not re-made. Throws core::InputError naming the file when one is missing, not JSON, or not
/// the format.
[[nodiscard]] SegmentationResult readSegmentation(const std::filesystem::path& run);

}  // namespace pomeseg::segmentation
