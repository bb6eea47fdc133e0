/// @brief Locating the shipped datasets (scene presets, samples) for installed and build-tree programs.
#pragma once

#include <filesystem>

namespace pomeseg::io {

/// $POMESEG_DATASETS if set; else <exe>/../share/pomeseg/datasets when the program is installed;
/// else `sourceTreeFallback` (the source tree's datasets/, compiled into build-tree programs).
[[nodiscard]] std::filesystem::path datasetsDirectory(const std::filesystem::path& sourceTreeFallback);

}  // namespace pomeseg::io
