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

/// Throws core::InputError naming `what` when the effective user cannot create files in `folder`: read-only for this
/// user ("permission denied") or on a read-only file system. Other failures (missing, not a folder) are left to the
/// caller's own checks.
void requireWritableFolder(const std::filesystem::path& folder, const std::string& what);

/// Throws core::InputError naming `path` when the effective user cannot make it (a file, or a folder with its
/// parents): the nearest folder above it that exists (or `path` itself, an existing folder to write into) is
/// read-only (requireWritableFolder), or a file stands where a folder should be. For checking an output before the
/// work that fills it.
void requireCreatable(const std::filesystem::path& path);

/// Writes `text` to `target` atomically (as above); throws core::InputError when it cannot.
void writeTextFile(const std::filesystem::path& target, const std::string& text);

}  // namespace pomeseg::io
