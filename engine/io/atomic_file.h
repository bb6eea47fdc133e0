/// @brief Atomic file replacement: write to a sibling temporary, then rename over the target.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace pomeseg::io {

/// Calls `write(tmpPath)` and renames the temporary onto `target` when it returns normally. On an
/// exception the temporary is removed, the target is untouched and the exception propagates.
void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& tmpPath)>& write);

/// Writes `text` to `target` atomically (as above); throws core::InputError when it cannot.
void writeTextFile(const std::filesystem::path& target, const std::string& text);

}  // namespace pomeseg::io
