/// @brief Small JSON and text files: read with a size cap and clear errors, written atomically.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace pomeseg::io {

constexpr std::uintmax_t kMaxJsonFileBytes = 64U << 20U;

/// The whole file as bytes. Throws core::InputError naming the file: "no such file", "cannot
/// open file", or "larger than N MiB" (checked before reading, so a huge file costs nothing).
[[nodiscard]] std::string readTextFile(const std::filesystem::path& path, std::uintmax_t maxBytes = kMaxJsonFileBytes);

/// readTextFile, then JSON parsing; any JSON error (syntax, a number too large for a double,
/// truncation) becomes core::InputError "not valid JSON: …".
[[nodiscard]] nlohmann::json readJsonFile(const std::filesystem::path& path,
                                          std::uintmax_t maxBytes = kMaxJsonFileBytes);

/// Parses `text` from `source` with the same error as readJsonFile.
[[nodiscard]] nlohmann::json parseJson(const std::string& text, const std::string& source);

/// `value` as an integer in [lo, hi]. Throws core::InputError naming `source` and `what` when it is not an integer
/// (3.5, 1e300, "7", null: nlohmann's get<int>() would truncate a float, or overflow on it) or is out of range.
[[nodiscard]] std::int64_t integerIn(const nlohmann::json& value, std::int64_t lo, std::int64_t hi,
                                     const std::string& source, const std::string& what);

/// Writes `json` (indented) to a temporary file renamed over `path`; throws core::InputError
/// when the folder is missing or the disk is full.
void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& json);

}  // namespace pomeseg::io
