#include "engine/io/pcd_header.h"

#include "engine/core/error.h"
#include "engine/io/header_text.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <map>

namespace pomeseg::io {
namespace {

using detail::HeaderLine;
using detail::parseCount;
using detail::splitWords;

constexpr std::uint64_t kMaxHeaderBytes = 1U << 20U;

bool isDataLine(std::string_view line) {
  return line.rfind("DATA", 0) == 0;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& reason) {
  throw core::InputError(path.string(), reason);
}

std::string lineRef(const HeaderLine& line) {
  return "header line " + std::to_string(line.number);
}

std::uint64_t countOf(const std::filesystem::path& path, const HeaderLine& line, const std::string& word,
                      const char* key) {
  const auto value = parseCount(word);
  if (!value) {
    fail(path, lineRef(line) + ": " + key + " '" + word + "' is not a non-negative integer");
  }
  return *value;
}

void checkBodySize(const CloudFileInfo& info) {
  const std::uint64_t available = info.fileSize - info.dataOffset;
  const std::uint64_t step = info.pointStep();
  if (info.encoding == "binary") {
    const std::uint64_t needed = info.points * step;
    if (available < needed) {
      fail(info.path, "truncated: " + std::to_string(info.points) + " points need " + std::to_string(needed) +
                          " bytes of binary data, the file has " + std::to_string(available));
    }
  } else if (info.encoding == "binary_compressed") {
    if (info.points == 0) {
      return;
    }
    if (available < 8) {
      fail(info.path, "truncated: no compressed data after the header");
    }
    std::ifstream in(info.path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(info.dataOffset));
    std::array<char, 8> sizes{};
    in.read(sizes.data(), sizes.size());
    std::uint32_t compressed = 0;
    std::uint32_t uncompressed = 0;
    std::memcpy(&compressed, sizes.data(), 4);
    std::memcpy(&uncompressed, sizes.data() + 4, 4);
    if (uncompressed != info.points * step) {
      fail(info.path, "corrupt compressed data: it unpacks to " + std::to_string(uncompressed) + " bytes, " +
                          std::to_string(info.points) + " points need " + std::to_string(info.points * step));
    }
    if (compressed == 0 || compressed > available - 8) {
      fail(info.path, "truncated: compressed data of " + std::to_string(compressed) + " bytes, the file has " +
                          std::to_string(available - 8));
    }
  } else {  // ascii: at least one character and one separator per value
    std::uint64_t values = 0;
    for (const auto& f : info.fields) {
      values += f.count;
    }
    const std::uint64_t minimum = info.points == 0 ? 0 : info.points * values * 2 - 1;
    if (available < minimum) {
      fail(info.path, "truncated: " + std::to_string(info.points) + " ascii points need at least " +
                          std::to_string(minimum) + " bytes, the file has " + std::to_string(available));
    }
  }
}

}  // namespace

CloudFileInfo readPcdHeader(const std::filesystem::path& path, const ReadLimits& limits) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail(path, "is a directory, not a point cloud file");
  }
  const auto fileSize = std::filesystem::file_size(path, ec);
  if (ec) {
    fail(path, std::filesystem::exists(path) ? "cannot read file size: " + ec.message() : "no such file");
  }
  if (fileSize == 0) {
    fail(path, "empty file (0 bytes)");
  }
  const auto lines = detail::readHeaderLines(path, kMaxHeaderBytes, &isDataLine);
  if (!lines) {
    fail(path, "not a PCD file: no 'DATA' line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
  }

  CloudFileInfo info;
  info.path = path;
  info.format = CloudFormat::Pcd;
  info.fileSize = fileSize;
  std::vector<std::string> names;
  std::vector<std::string> sizes;
  std::vector<std::string> types;
  std::vector<std::string> counts;
  std::optional<std::uint64_t> width;
  std::optional<std::uint64_t> height;
  std::optional<std::uint64_t> points;
  std::map<std::string, std::uint32_t> seen;

  for (const HeaderLine& line : *lines) {
    auto words = splitWords(line.text);
    if (words.empty() || words.front().front() == '#') {
      continue;
    }
    const std::string key = words.front();
    words.erase(words.begin());
    if (key != "DATA" && seen[key]++ > 0) {
      fail(path, lineRef(line) + ": '" + key + "' appears twice");
    }
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;  // PCL reads both; nothing to validate for our purposes beyond presence
    }
    if (key == "FIELDS" || key == "COLUMNS") {
      names = words;
    } else if (key == "SIZE") {
      sizes = words;
    } else if (key == "TYPE") {
      types = words;
    } else if (key == "COUNT") {
      counts = words;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (words.size() != 1) {
        fail(path, lineRef(line) + ": " + key + " needs exactly one value");
      }
      const auto value = countOf(path, line, words.front(), key.c_str());
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = value;
    } else if (key == "DATA") {
      if (words.size() != 1 || (words[0] != "ascii" && words[0] != "binary" && words[0] != "binary_compressed")) {
        fail(path, lineRef(line) + ": DATA must be ascii, binary or binary_compressed");
      }
      info.encoding = words[0];
      info.dataOffset = line.endOffset;
      info.headerLines = line.number;
    } else {
      fail(path, lineRef(line) + ": unknown header keyword '" + key.substr(0, 40) + "' (not a PCD file?)");
    }
  }

  if (names.empty()) {
    fail(path, "header has no FIELDS line");
  }
  if (names.size() > limits.maxFields) {
    fail(path, "header declares " + std::to_string(names.size()) + " fields, more than the limit of " +
                   std::to_string(limits.maxFields));
  }
  if (sizes.size() != names.size() || types.size() != names.size()) {
    fail(path, "header declares " + std::to_string(names.size()) + " FIELDS but " + std::to_string(sizes.size()) +
                   " SIZE and " + std::to_string(types.size()) + " TYPE entries");
  }
  if (!counts.empty() && counts.size() != names.size()) {
    fail(path, "header declares " + std::to_string(names.size()) + " FIELDS but " + std::to_string(counts.size()) +
                   " COUNT entries");
  }
  std::uint64_t totalValues = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    FieldInfo field;
    field.name = names[i];
    const auto size = parseCount(sizes[i]);
    if (!size || (*size != 1 && *size != 2 && *size != 4 && *size != 8)) {
      fail(path, "field '" + field.name + "': SIZE '" + sizes[i] + "' must be 1, 2, 4 or 8");
    }
    field.size = static_cast<std::uint32_t>(*size);
    if (types[i].size() != 1 || std::string_view("FUI").find(types[i][0]) == std::string_view::npos) {
      fail(path, "field '" + field.name + "': TYPE '" + types[i] + "' must be F, U or I");
    }
    field.type = types[i][0];
    if (field.type == 'F' && field.size != 4 && field.size != 8) {
      fail(path, "field '" + field.name + "': floating-point fields must have SIZE 4 or 8, not " + sizes[i]);
    }
    const auto count = counts.empty() ? std::optional<std::uint64_t>{1} : parseCount(counts[i]);
    if (!count || *count == 0 || *count > limits.maxFields) {
      fail(path, "field '" + field.name + "': COUNT '" + (counts.empty() ? "1" : counts[i]) + "' must be 1.." +
                     std::to_string(limits.maxFields));
    }
    field.count = static_cast<std::uint32_t>(*count);
    totalValues += field.count;
    info.fields.push_back(field);
  }
  if (totalValues > limits.maxFields) {
    fail(path, "header declares " + std::to_string(totalValues) + " values per point, more than the limit of " +
                   std::to_string(limits.maxFields));
  }
  for (const char* axis : {"x", "y", "z"}) {
    const auto it =
        std::find_if(info.fields.begin(), info.fields.end(), [&](const FieldInfo& f) { return f.name == axis; });
    if (it == info.fields.end()) {
      fail(path, std::string("has no '") + axis + "' field: not a point cloud with coordinates");
    }
    if (it->type != 'F' || it->count != 1) {
      fail(path, std::string("field '") + axis + "' must be one float value per point");
    }
  }

  if (!width) {
    fail(path, "header has no WIDTH line");
  }
  info.width = *width;
  info.height = height.value_or(1);
  if (info.height == 0 && info.width != 0) {
    fail(path, "HEIGHT is 0 but WIDTH is " + std::to_string(info.width));
  }
  const std::uint64_t declared = points.value_or(info.width * info.height);
  if (info.height != 0 && info.width > limits.maxPoints / info.height) {
    fail(path, "WIDTH " + std::to_string(info.width) + " x HEIGHT " + std::to_string(info.height) +
                   " is more than the limit of " + std::to_string(limits.maxPoints) + " points");
  }
  if (declared != info.width * info.height) {
    fail(path, "POINTS " + std::to_string(declared) + " does not match WIDTH x HEIGHT = " + std::to_string(info.width) +
                   " x " + std::to_string(info.height));
  }
  if (declared > limits.maxPoints) {
    fail(path, "header claims " + std::to_string(declared) + " points, more than the limit of " +
                   std::to_string(limits.maxPoints));
  }
  info.points = declared;
  if (info.encoding.empty()) {
    fail(path, "header has no DATA line");
  }
  checkBodySize(info);
  return info;
}

}  // namespace pomeseg::io
