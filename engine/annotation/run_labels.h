/// @brief Labels from a run folder: the segmentation's point estimate (pre-labels, exports) and the simulated ground
/// truth.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::annotation {

/// A run's registered map and labels for each of its points, in map.pcd's order.
struct RunLabels {
  core::PointCloud map;  ///< map.pcd without its label / part / view fields
  core::PointLabels labels;
  std::vector<std::int32_t> pointPart;  ///< each point's supervoxel (map.pcd's `part`), −1 for none
};

/// The point estimate of RUN (map.pcd's `part` field and segmentation.json's parts): a point of
/// a part assigned to apple k is class "apple", instance k + 1, with the part's association
/// entropy; a point of any other part is "background" (instance 0, the part's entropy); a point
/// in no part is "unlabelled" (entropy 0). Throws core::InputError naming the file at fault.
/// RUN/`mapFile` without its run fields (label, part, view, object): the cloud labels of that map belong to.
[[nodiscard]] core::PointCloud runMap(const std::filesystem::path& run, const std::string& mapFile);

[[nodiscard]] RunLabels pointEstimateLabels(const std::filesystem::path& run, const core::ClassTable& table);

/// Labels from per-part results: a point of part p (pointPart, −1: none) is class "apple",
/// instance partApple[p] + 1 when partApple[p] ≥ 0, else "background", with entropy
/// partEntropy[p] (bits); points in no part (or a part beyond the lists) are unlabelled,
/// entropy 0. Throws core::InputError when the table lacks "apple" or "background".
[[nodiscard]] core::PointLabels labelsFromParts(const std::vector<std::int32_t>& pointPart,
                                                const std::vector<int>& partApple,
                                                const std::vector<float>& partEntropy, const core::ClassTable& table);

/// The simulated ground truth of RUN's map (map.pcd's `label` field: the scene's instance id per
/// point) with the classes of `sceneGroundTruth` (scene_gt.json "instances"): apples keep their
/// instance id, stuff (leaf, branch, trellis posts and wires, background) has instance 0.
/// nullopt when the map has no `label` field (a real scan). `mapFile`: "map.pcd", or "map_full.pcd" (the map before
/// the colour filter).
[[nodiscard]] std::optional<core::PointLabels> simulatedGroundTruth(const std::filesystem::path& run,
                                                                    const std::filesystem::path& sceneGroundTruth,
                                                                    const core::ClassTable& table,
                                                                    const std::string& mapFile = "map.pcd");

}  // namespace pomeseg::annotation
