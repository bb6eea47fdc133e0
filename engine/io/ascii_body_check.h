/// @brief Strict check of an ascii PCD / PLY body (value counts and numbers) before PCL parses it.
#pragma once

#include "engine/io/cloud_file_info.h"

namespace pomeseg::io::detail {

/// Throws core::InputError naming the first line whose value count is wrong or that holds
/// something other than a number ("nan" and "inf" are numbers), or saying how many point lines
/// are missing. PCL would silently read such values as 0 or NaN.
void checkAsciiBody(const CloudFileInfo& info);

}  // namespace pomeseg::io::detail
