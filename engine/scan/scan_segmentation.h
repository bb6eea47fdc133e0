/// @brief A scan's final segmentation, continuing the scan's streaming posterior instead of starting over.

#include "engine/core/progress.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/segmentation/segmentation.h"

#include <optional>
#include <stop_token>

namespace pomeseg::scan {

/// The final segmentation of a scan's map: continues `previous` (the scan's last interim posterior) when there is one
/// and the method samples: each chain starts from its carried-over state, so a third of the burn-in is kept and the
/// same number of samples follows; otherwise a fresh segmentParts. Then the apples' free-space evidence against the map
/// before the colour filter (segmentation::applyFreeSpace).
[[nodiscard]] segmentation::SegmentationResult segmentScan(
    const perception::PipelineResult& map, const segmentation::SegmentationConfig& config,
    const std::optional<segmentation::SegmentationResult>& previous, const core::Progress& progress = {},
    const std::stop_token& stop = {}, const segmentation::SampleSink& sink = {});

/// The sampler settings of a continued run: burn-in cut to a third (at least one sweep), as many kept sweeps as
/// `config`, no refitting start.
[[nodiscard]] segmentation::SegmentationConfig continuedConfig(const segmentation::SegmentationConfig& config);

}  // namespace pomeseg::scan
