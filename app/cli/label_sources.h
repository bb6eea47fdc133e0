/// @brief Where pomeseg-cli's label commands take labels from: a run folder, a labelled PCD / PLY, or a SemanticKITTI
/// .label.
#pragma once

#include "engine/core/point_labels.h"

#include <filesystem>
#include <optional>

namespace pomeseg::cli {

/// The class table of --classes FILE, or the standard one.
[[nodiscard]] core::ClassTable classTableOption(const std::string& file);

/// Labels from `source`: a run folder (its point estimate), a .pcd / .ply with label fields, or
/// a .label (which needs `points`, the size of the cloud it labels). Throws core::InputError
/// naming the source.
[[nodiscard]] core::PointLabels loadLabels(const std::filesystem::path& source, const core::ClassTable& table,
                                           std::optional<std::size_t> points = std::nullopt);

}  // namespace pomeseg::cli
