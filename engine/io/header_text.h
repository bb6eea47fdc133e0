/// @brief Bounded reading of a text header at the start of a possibly binary, possibly hostile file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pomeseg::io::detail {

/// One header line with the byte offset just past its end-of-line.
struct HeaderLine {
  std::string text;  ///< without the end-of-line (\n or \r\n)
  std::uint64_t endOffset = 0;
  std::uint32_t number = 0;  ///< 1-based line number
};

/// Reads lines from the first `maxBytes` bytes of `path` until `isLast(line)` is true.
/// Returns nullopt when no such line appears in that window; throws InputError when the file
/// cannot be opened.
[[nodiscard]] std::optional<std::vector<HeaderLine>> readHeaderLines(const std::filesystem::path& path,
                                                                     std::uint64_t maxBytes,
                                                                     bool (*isLast)(std::string_view line));

/// Splits on blanks (spaces and tabs).
[[nodiscard]] std::vector<std::string> splitWords(std::string_view line);

/// Parses a non-negative integer that must fit in uint64; nullopt for anything else ("-1", "1e3", "x").
[[nodiscard]] std::optional<std::uint64_t> parseCount(const std::string& word);

}  // namespace pomeseg::io::detail
