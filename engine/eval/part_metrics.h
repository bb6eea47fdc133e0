/// @brief Part-level metrics of a run with simulated ground truth: wrong associations and entropy AUROC.
#pragma once

#include "engine/core/point_cloud.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <vector>

namespace pomeseg::eval {

/// One bin of a calibration (reliability) diagram: parts whose stated probability of being right is in [low, high).
struct CalibrationBin {
  double low = 0.0;
  double high = 0.0;
  std::size_t parts = 0;
  double meanConfidence = 0.0;
  double accuracy = 0.0;  ///< the share of them rightly associated
};

struct PartAssociationMetrics {
  std::size_t parts = 0;
  std::size_t wrong = 0;  ///< parts wrongly associated in the point estimate
  double auroc = 0.0;     ///< entropy telling wrong from correct parts (NaN if a class is empty)
  double meanEntropyWrong = 0.0;
  double meanEntropyCorrect = 0.0;
  /// When the posterior's per-part association probabilities are given: ten bins of [0, 1] and the expected
  /// calibration error Σ (nᵢ / n) |accuracyᵢ − confidenceᵢ| (NaN without probabilities).
  std::vector<CalibrationBin> reliability;
  double ece = 0.0;
};

/// ECE and the ten-bin reliability diagram of (confidence, right) pairs.
void reliabilityOf(const std::vector<double>& confidence, const std::vector<bool>& right, PartAssociationMetrics& m);
/// Adds the diagram `more` to `pooled` (the same ten bins; an empty `pooled` takes `more`'s), each bin's means
/// weighted by its parts: the diagram of every part of both.
void poolCalibrationBins(std::vector<CalibrationBin>& pooled, const std::vector<CalibrationBin>& more);
/// Σ nᵢ |accuracyᵢ − confidenceᵢ| / Σ nᵢ over a diagram's bins (NaN when it holds no part).
[[nodiscard]] double expectedCalibrationError(const std::vector<CalibrationBin>& bins);

/// The same from memory: `map` carries the points' "label" (true instance) and "part" fields; per part its cluster in
/// the point estimate (−1: background) and its association entropy; `appleIds` are the true instances that are apples.
[[nodiscard]] PartAssociationMetrics partAssociations(const core::PointCloud& map,
                                                      const std::vector<std::int32_t>& partCluster,
                                                      const std::vector<double>& partEntropy,
                                                      const std::set<int>& appleIds,
                                                      const std::vector<double>& associationProbability = {});

/// A part's true instance is the majority ground-truth label of its points (map.pcd's "label"
/// and "part" fields); a point-estimate cluster's is the majority over its parts. A part is
/// wrongly associated when it belongs to an apple but its cluster is another apple's (or it is in
/// the background), or when it is not an apple but was put in a fruit cluster. nullopt when the run has no ground truth
/// (no labels or no entropy). Throws core::InputError for unreadable files.
[[nodiscard]] std::optional<PartAssociationMetrics> evaluatePartAssociations(
    const std::filesystem::path& runDirectory, const std::filesystem::path& sceneGroundTruth);

}  // namespace pomeseg::eval
