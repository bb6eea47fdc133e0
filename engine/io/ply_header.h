/// @brief Validating parser for PLY headers, run before PCL so broken files fail with a clear reason.
#pragma once

#include "engine/io/cloud_file_info.h"

#include <filesystem>

namespace pomeseg::io {

/// Parses and validates the header of the PLY file at `path` against the file's size. `fields`
/// of the result are the scalar properties of the `vertex` element. Throws core::InputError.
[[nodiscard]] CloudFileInfo readPlyHeader(const std::filesystem::path& path, const ReadLimits& limits = {});

}  // namespace pomeseg::io
