/// @brief Validating parser for PCD headers, run before PCL so broken files fail with a clear reason.
#pragma once

#include "engine/io/cloud_file_info.h"

#include <filesystem>

namespace pomeseg::io {

/// Parses and validates the header of the PCD file at `path` against the file's size.
/// Throws core::InputError naming the file and the line or field at fault.
[[nodiscard]] CloudFileInfo readPcdHeader(const std::filesystem::path& path, const ReadLimits& limits = {});

}  // namespace pomeseg::io
