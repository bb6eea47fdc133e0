/// @brief Atomic file replacement: write to a sibling temporary, then rename over the target.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace pomeseg::io {

/// Calls `write(tmpPath)` and renames the temporary onto `target` when it returns normally. On an
/// exception the temporary is removed, the target is untouched and the exception propagates. The temporary is the
/// hidden ".NAME.tmp-HOST-PID-N" beside the target; after the first save of a process into a folder, the
/// temporaries that killed writers of this host left there are removed (a live process's, or another host's, stay).
///
/// Threading: safe to call concurrently (on different targets).
void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& tmpPath)>& write);

/// Writes `text` to `target` atomically (as above); throws core::InputError when it cannot.
void writeTextFile(const std::filesystem::path& target, const std::string& text);

}  // namespace pomeseg::io
