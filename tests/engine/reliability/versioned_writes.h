/// @brief Versioned writes of each kind of user file, and readers that say which version is on disk (kill harness).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::test {

/// The kinds of user file the kill harness checks: "json" (run folders, sessions, settings), "cloud-pcd",
/// "cloud-ply", "labels" (SemanticKITTI), "project" (a label project: JSON and two data files), "batch-record".
[[nodiscard]] const std::vector<std::string>& writeKinds();

/// Writes version `version` (1 or 2) of `kind`'s file in `folder` the way pomeseg saves it. Throws what the writer
/// throws.
void writeVersion(const std::string& kind, const std::filesystem::path& folder, int version);

/// Which version of `kind`'s file `folder` holds, read with pomeseg's own reader and checked whole (every point,
/// label and payload byte of one version). Throws core::InputError (or std::runtime_error for a mixed or torn
/// version) when the reader refuses it.
[[nodiscard]] int readVersion(const std::string& kind, const std::filesystem::path& folder);

}  // namespace pomeseg::test
