#include "engine/scan/scan_segmentation.h"

#include "engine/scan/active_scan.h"

#include <algorithm>

namespace pomeseg::scan {

segmentation::SegmentationConfig continuedConfig(const segmentation::SegmentationConfig& config) {
  segmentation::SegmentationConfig continued = config;
  auto& sampler = continued.sampler;
  const int kept = std::max(0, sampler.sweeps - sampler.burnIn);
  sampler.burnIn = std::max(1, sampler.burnIn / 3);
  sampler.sweeps = sampler.burnIn + kept;
  sampler.refitStartSweeps = 0;
  return continued;
}

segmentation::SegmentationResult segmentScan(const perception::PipelineResult& map,
                                             const segmentation::SegmentationConfig& config,
                                             const std::optional<segmentation::SegmentationResult>& previous,
                                             const core::Progress& progress, const std::stop_token& stop,
                                             const segmentation::SampleSink& sink) {
  const segmentation::SensorViewpoints viewpoints = sensorViewpoints(map);
  const core::PointCloud& seen = map.mapFull.empty() ? map.map : map.mapFull;
  segmentation::SegmentationResult result =
      previous && config.method != "baseline" && previous->method == config.method && !previous->run.finalStates.empty()
          ? segmentation::segmentPartsContinuing(map.parts, map.map, viewpoints, continuedConfig(config), *previous,
                                                 progress, stop, sink, &seen)
          : segmentation::segmentParts(map.parts, map.map, viewpoints, config, progress, stop, sink, &seen);
  segmentation::applyFreeSpace(result, seen, viewpoints);
  return result;
}

}  // namespace pomeseg::scan
