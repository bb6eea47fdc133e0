#include "engine/io/header_text.h"

#include "engine/core/error.h"

#include <charconv>
#include <fstream>

namespace pomeseg::io::detail {

std::optional<std::vector<HeaderLine>> readHeaderLines(const std::filesystem::path& path, std::uint64_t maxBytes,
                                                       bool (*isLast)(std::string_view line)) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw core::InputError(path.string(), "cannot open file for reading");
  }
  std::string buffer(maxBytes, '\0');
  in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  buffer.resize(static_cast<std::size_t>(in.gcount()));

  std::vector<HeaderLine> lines;
  std::size_t start = 0;
  while (start < buffer.size()) {
    const std::size_t eol = buffer.find('\n', start);
    if (eol == std::string::npos) {
      return std::nullopt;  // the header's last line must end with a newline inside the window
    }
    std::string text = buffer.substr(start, eol - start);
    if (!text.empty() && text.back() == '\r') {
      text.pop_back();
    }
    lines.push_back({std::move(text), eol + 1, static_cast<std::uint32_t>(lines.size() + 1)});
    if (isLast(lines.back().text)) {
      return lines;
    }
    start = eol + 1;
  }
  return std::nullopt;
}

std::vector<std::string> splitWords(std::string_view line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) {
      ++i;
    }
    const std::size_t begin = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
      ++i;
    }
    if (i > begin) {
      words.emplace_back(line.substr(begin, i - begin));
    }
  }
  return words;
}

std::optional<std::uint64_t> parseCount(const std::string& word) {
  std::uint64_t value = 0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc{} || ptr != end || word.empty()) {
    return std::nullopt;
  }
  return value;
}

}  // namespace pomeseg::io::detail
