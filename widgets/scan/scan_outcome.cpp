#include "widgets/scan/scan_outcome.h"

#include "engine/annotation/run_labels.h"
#include "engine/annotation/run_views.h"
#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/segmentation/segmentation_reader.h"
#include "widgets/scan/scan_overlays.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>
#include <unordered_set>

namespace pomeseg::widgets {
namespace {

/// Each part's apple id (−1: background) from the apples' part lists.
std::vector<int> partApples(std::size_t parts, const std::vector<segmentation::AppleEstimate>& apples) {
  std::vector<int> partApple(parts, -1);
  for (const auto& apple : apples) {
    for (const std::uint32_t part : apple.partIds) {
      if (part < partApple.size()) {
        partApple[part] = apple.id;
      }
    }
  }
  return partApple;
}

std::uint64_t pointKey(const Eigen::Vector3f& p) {
  return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(p.x())) * 0x9E3779B97F4A7C15ULL) ^
         (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(p.y())) * 0xC2B2AE3D27D4EB4FULL) ^
         std::bit_cast<std::uint32_t>(p.z());
}

/// The finite points of `full` that `kept` does not hold (the same coordinates), without colours or fields: what the
/// colour filter removed from the map. A rare hash collision only drops a context point.
std::shared_ptr<const core::PointCloud> filteredOut(const core::PointCloud& full, const core::PointCloud& kept) {
  std::unordered_set<std::uint64_t> keptKeys;
  keptKeys.reserve(kept.size());
  for (const auto& p : kept.points) {
    keptKeys.insert(pointKey(p));
  }
  auto context = std::make_shared<core::PointCloud>();
  for (const auto& p : full.points) {
    if (core::isFinitePoint(p) && keptKeys.count(pointKey(p)) == 0) {
      context->points.push_back(p);
    }
  }
  context->width = static_cast<std::uint32_t>(context->points.size());
  return context;
}

/// The apples' ids, drawn just above each apple in its Objects colour.
void addAppleLabels(SceneOverlay& overlay, const std::vector<segmentation::AppleEstimate>& apples) {
  for (const auto& apple : apples) {
    const Eigen::Vector3d top = apple.centre + Eigen::Vector3d(0.0, 0.0, apple.radius + 0.006);
    overlay.labels.push_back({top.cast<float>(), "#" + std::to_string(apple.id), core::categoricalColor(apple.id)});
  }
}

/// The outcome of a map whose points are in `pointPart` of `parts` supervoxels; `full` (may be null) is the map before
/// the colour filter, for the context.
ScanOutcome outcomeOf(const core::PointCloud& map, const core::PointCloud* full,
                      const std::vector<std::int32_t>& pointPart, std::size_t parts,
                      const segmentation::SegmentationResult& segmentation, const std::vector<core::Pose>& cameras,
                      const std::vector<std::string>& warnings, double seconds) {
  ScanOutcome outcome;
  outcome.map = std::make_shared<const core::PointCloud>(map);
  if (full != nullptr && !full->empty()) {
    outcome.context = filteredOut(*full, map);
  }

  const auto& object = segmentation.posterior.object;
  std::vector<core::Rgb8> objectColors(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    objectColors[p] = core::categoricalColor(p < object.size() ? object[p] : -1);
  }
  outcome.objects = colouredByPart(map, pointPart, objectColors);

  const auto& entropy = segmentation.posterior.entropy;
  const double top = entropy.empty() ? 0.0 : *std::max_element(entropy.begin(), entropy.end());
  outcome.entropyMax = std::max(0.05, std::ceil(top * 100.0) / 100.0);
  std::vector<core::Rgb8> entropyColors(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    entropyColors[p] = core::viridis(p < entropy.size() ? entropy[p] / outcome.entropyMax : 0.0);
  }
  outcome.entropy = colouredByPart(map, pointPart, entropyColors);

  outcome.apples = segmentation.apples;
  const std::vector<float> partEntropy(entropy.begin(), entropy.end());
  outcome.preLabels = annotation::labelsFromParts(pointPart, partApples(parts, segmentation.apples), partEntropy,
                                                  core::ClassTable::standard());
  outcome.pointPart = pointPart;

  outcome.overlay = viewsOverlay(cameras, {});
  for (const auto& surface : segmentation.surfaces) {
    SceneOverlay::Mesh mesh;
    mesh.vertices = surface.vertices;
    mesh.faces = surface.faces;
    for (const float sd : surface.stddev) {
      mesh.colors.push_back(core::magma(sd / outcome.surfaceStdMax));  // its own palette beside the entropy's
    }
    outcome.overlay.meshes.push_back(std::move(mesh));
  }
  addAppleLabels(outcome.overlay, segmentation.apples);
  for (const auto& w : warnings) {
    outcome.warnings << QString::fromStdString(w);
  }
  for (const auto& w : segmentation.warnings) {
    outcome.warnings << QString::fromStdString(w);
  }
  outcome.seconds = seconds;
  outcome.segmentationSeconds = segmentation.seconds;
  outcome.segmentationContinued = segmentation.continued;
  return outcome;
}

}  // namespace

ScanOutcome makeScanOutcome(const perception::PipelineResult& result,
                            const segmentation::SegmentationResult& segmentation,
                            const std::vector<core::Pose>& cameras, const std::vector<std::string>& warnings,
                            double seconds) {
  return outcomeOf(result.map, &result.mapFull, result.parts.pointPart, result.parts.parts.size(), segmentation,
                   cameras, warnings, seconds);
}

RunOutcome runOutcome(const std::filesystem::path& run) {
  // The run's map and each point's part, checked against segmentation.json's parts, as the annotation side reads it.
  const annotation::RunLabels map = annotation::pointEstimateLabels(run, core::ClassTable::standard());
  const segmentation::SegmentationResult segmentation = segmentation::readSegmentation(run);
  std::vector<core::Pose> cameras;
  try {
    for (const auto& [index, pose] : annotation::runCameraPoses(run)) {
      cameras.push_back(pose);
    }
  } catch (const core::InputError&) {
    // A segmented cloud has no views: no frustums.
  }
  std::optional<core::PointCloud> full;
  if (std::filesystem::exists(run / "map_full.pcd")) {
    full = io::readCloud(run / "map_full.pcd").cloud;  // a bad file is named like the others
  }
  RunOutcome result;
  result.outcome = outcomeOf(map.map, full ? &*full : nullptr, map.pointPart, segmentation.posterior.entropy.size(),
                             segmentation, cameras, {}, segmentation.seconds);
  result.logJointTrace = segmentation.run.logJointTrace;
  result.componentTrace = segmentation.run.componentTrace;
  result.burnIn = segmentation.run.logJointTrace.empty() ? 0 : segmentation.config.sampler.burnIn;
  return result;
}

}  // namespace pomeseg::widgets
