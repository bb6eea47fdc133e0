/// @brief Where a file named inside a folder really lies once links are followed: for files that name other files.
#pragma once

#include <filesystem>
#include <optional>

namespace pomeseg::io {

/// `file`'s path relative to `folder` with every link of both followed (the file need not exist), or nullopt when it
/// lies outside the folder or cannot be resolved. Readers of files someone else may have written (projects, sessions)
/// use it so that a name inside them cannot reach out of their folder through a link.
[[nodiscard]] std::optional<std::filesystem::path> resolvedInside(const std::filesystem::path& folder,
                                                                  const std::filesystem::path& file);

}  // namespace pomeseg::io
