/// @brief Writing core::PointCloud as PCD or PLY (through PCL), atomically.
#pragma once

#include "engine/core/point_cloud.h"

#include <filesystem>

namespace pomeseg::io {

enum class CloudEncoding {
  Binary,            ///< PCD "binary" / PLY "binary_little_endian"
  BinaryCompressed,  ///< PCD "binary_compressed" (PLY falls back to binary)
  Ascii,             ///< human-readable; large
};

/// Writes `cloud` to `path` (format from the extension). The file appears atomically: it is
/// written beside the target and renamed, so a crash never leaves a half-written file and never
/// destroys the previous one. Throws core::InputError on failure (the target is untouched).
void writeCloud(const std::filesystem::path& path, const core::PointCloud& cloud,
                CloudEncoding encoding = CloudEncoding::BinaryCompressed);

}  // namespace pomeseg::io
