/// @brief Writing a run folder (map.pcd, map_full.pcd, segmentation.json, report.json) of a pipeline result.
#pragma once

#include "engine/perception/scan_pipeline.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace pomeseg::perception {

/// segmentation.json: the parts (id, centroid, normal, colour, point count), their adjacency, and
/// the fields later stages fill in (objects, per-part entropy, samples).
[[nodiscard]] nlohmann::json segmentationJson(const PartSet& parts);

/// Creates `directory` if needed and writes every file atomically. `input` describes where the
/// data came from and is stored in report.json. Throws core::InputError when a file cannot be written.
void writeRunFolder(const std::filesystem::path& directory, const PipelineResult& result, const nlohmann::json& input);

}  // namespace pomeseg::perception
