#include "engine/io/ascii_body_check.h"

#include "engine/core/error.h"

#include <cctype>
#include <charconv>
#include <fstream>
#include <string>
#include <string_view>

namespace pomeseg::io::detail {
namespace {

constexpr std::size_t kMaxLineBytes = 1U << 20U;

bool isNumber(std::string_view token) {
  std::string_view t = token;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    t.remove_prefix(1);
  }
  std::string lower(t);
  for (char& c : lower) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (lower == "nan" || lower == "inf" || lower == "infinity") {
    return true;
  }
  double value = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  return ec == std::errc{} && ptr == t.data() + t.size();
}

}  // namespace

void checkAsciiBody(const CloudFileInfo& info) {
  std::uint64_t valuesPerPoint = 0;
  for (const auto& f : info.fields) {
    valuesPerPoint += f.count;
  }
  std::ifstream in(info.path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(info.dataOffset));
  const auto fail = [&](std::uint64_t lineNumber, const std::string& reason) {
    throw core::InputError(info.path.string(), "line " + std::to_string(lineNumber) + ": " + reason);
  };

  std::uint64_t lineNumber = info.headerLines;
  std::uint64_t skipped = 0;
  std::uint64_t pointLines = 0;
  std::string line;
  while (pointLines < info.points) {
    line.clear();
    char c = 0;
    bool gotAny = false;
    while (in.get(c) && c != '\n') {
      gotAny = true;
      if (line.size() >= kMaxLineBytes) {
        fail(lineNumber + 1, "longer than " + std::to_string(kMaxLineBytes) + " bytes (binary data in an ascii file?)");
      }
      line.push_back(c);
    }
    if (!in && !gotAny) {
      break;  // end of file
    }
    ++lineNumber;
    if (skipped < info.asciiLinesBeforePoints) {
      ++skipped;
      continue;
    }
    std::uint64_t tokens = 0;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) != 0) {
        ++i;
      }
      const std::size_t begin = i;
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) == 0) {
        ++i;
      }
      if (i > begin) {
        const std::string_view token(line.data() + begin, i - begin);
        if (!isNumber(token)) {
          fail(lineNumber, "value '" + std::string(token.substr(0, 40)) + "' is not a number");
        }
        ++tokens;
      }
    }
    if (tokens == 0) {
      continue;  // blank line
    }
    if (tokens != valuesPerPoint) {
      fail(lineNumber, "has " + std::to_string(tokens) + " values, each point needs " + std::to_string(valuesPerPoint));
    }
    ++pointLines;
  }
  if (pointLines < info.points) {
    throw core::InputError(info.path.string(), "truncated: the header declares " + std::to_string(info.points) +
                                                   " points, the data has " + std::to_string(pointLines));
  }
}

}  // namespace pomeseg::io::detail
