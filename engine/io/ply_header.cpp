#include "engine/io/ply_header.h"

#include "engine/core/error.h"
#include "engine/io/header_text.h"

#include <algorithm>
#include <array>
#include <map>
#include <optional>

namespace pomeseg::io {
namespace {

using detail::HeaderLine;
using detail::parseCount;
using detail::splitWords;

constexpr std::uint64_t kMaxHeaderBytes = 1U << 20U;

bool isEndHeader(std::string_view line) {
  return line == "end_header";
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& reason) {
  throw core::InputError(path.string(), reason);
}

struct PlyType {
  char kind;
  std::uint32_t size;
};

std::optional<PlyType> plyType(const std::string& name) {
  static const std::map<std::string, PlyType> types = {
      {"char", {'I', 1}},  {"int8", {'I', 1}},    {"uchar", {'U', 1}},  {"uint8", {'U', 1}},
      {"short", {'I', 2}}, {"int16", {'I', 2}},   {"ushort", {'U', 2}}, {"uint16", {'U', 2}},
      {"int", {'I', 4}},   {"int32", {'I', 4}},   {"uint", {'U', 4}},   {"uint32", {'U', 4}},
      {"float", {'F', 4}}, {"float32", {'F', 4}}, {"double", {'F', 8}}, {"float64", {'F', 8}}};
  const auto it = types.find(name);
  return it == types.end() ? std::nullopt : std::optional<PlyType>(it->second);
}

/// PCL's PLY reader packs uchar red, green and blue (or diffuse_red, …) into one rgb field, and alpha into it: it
/// needs the three side by side in that order, and alpha after them. Otherwise it writes past its buffer (an
/// assertion aborts Debian's build: a PLY with 'blue' but no 'red' killed the program) or shifts the fields. Why the
/// vertex's colour properties break that, or nullopt.
std::optional<std::string> colorLayoutProblem(const std::vector<FieldInfo>& scalars) {
  const auto isByte = [](const FieldInfo& f) { return f.type == 'U' && f.size == 1; };
  const auto channel = [&](const FieldInfo& f) -> int {  // 0 red, 1 green, 2 blue, -1 not a colour byte
    if (!isByte(f)) {
      return -1;
    }
    for (int c = 0; c < 3; ++c) {
      const std::string name = std::array{"red", "green", "blue"}[static_cast<std::size_t>(c)];
      if (f.name == name || f.name == "diffuse_" + name) {
        return c;
      }
    }
    return -1;
  };
  std::vector<std::size_t> colors;
  std::vector<std::size_t> alphas;
  for (std::size_t i = 0; i < scalars.size(); ++i) {
    if (channel(scalars[i]) >= 0) {
      colors.push_back(i);
    } else if (isByte(scalars[i]) && scalars[i].name == "alpha") {
      alphas.push_back(i);
    }
  }
  constexpr const char* kRule = "colour properties must be uchar red, green, blue side by side in that order";
  if (colors.empty()) {
    return alphas.empty()
               ? std::nullopt
               : std::optional<std::string>(std::string("vertex has 'alpha' but no red, green, blue (") + kRule + ")");
  }
  const std::size_t first = colors.front();
  if (colors.size() != 3 || colors[2] != first + 2 || channel(scalars[first]) != 0 ||
      channel(scalars[first + 1]) != 1 || channel(scalars[first + 2]) != 2) {
    std::string names;
    for (const std::size_t i : colors) {
      names += (names.empty() ? "'" : ", '") + scalars[i].name.substr(0, 40) + "'";
    }
    return std::string("vertex ") + kRule + " (it has " + names + ")";
  }
  if (alphas.size() > 1 || (alphas.size() == 1 && alphas.front() < first + 3)) {
    return std::string("vertex ") + kRule + ", and one 'alpha' after them";
  }
  return std::nullopt;
}

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t minBytes = 0;  ///< fixed bytes per item (a list counts its length prefix only)
  std::uint64_t values = 0;    ///< scalar values per item (a list counts 1)
  std::vector<FieldInfo> scalars;
  std::vector<std::string> lists;
};

}  // namespace

CloudFileInfo readPlyHeader(const std::filesystem::path& path, const ReadLimits& limits) {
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
  const auto lines = detail::readHeaderLines(path, kMaxHeaderBytes, &isEndHeader);
  if (!lines || lines->empty() || lines->front().text != "ply") {
    fail(path, lines && !lines->empty() && lines->front().text != "ply"
                   ? "not a PLY file: the first line is not 'ply'"
                   : "not a PLY file: no 'end_header' line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
  }

  CloudFileInfo info;
  info.path = path;
  info.format = CloudFormat::Ply;
  info.fileSize = fileSize;
  info.dataOffset = lines->back().endOffset;
  info.headerLines = lines->back().number;
  std::vector<Element> elements;

  for (std::size_t i = 1; i + 1 < lines->size(); ++i) {
    const HeaderLine& line = (*lines)[i];
    const auto words = splitWords(line.text);
    const std::string where = "header line " + std::to_string(line.number);
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") {
      continue;
    }
    if (words[0] == "format") {
      if (words.size() != 3 ||
          (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian")) {
        fail(path, where + ": format must be ascii, binary_little_endian or binary_big_endian");
      }
      if (words[2] != "1.0") {
        fail(path, where + ": unsupported PLY version '" + words[2] + "'");
      }
      info.encoding = words[1];
    } else if (words[0] == "element") {
      if (words.size() != 3) {
        fail(path, where + ": 'element' needs a name and a count");
      }
      const auto count = parseCount(words[2]);
      if (!count) {
        fail(path, where + ": element count '" + words[2] + "' is not a non-negative integer");
      }
      elements.push_back({words[1], *count, 0, 0, {}, {}});
    } else if (words[0] == "property") {
      if (elements.empty()) {
        fail(path, where + ": 'property' before any 'element'");
      }
      Element& element = elements.back();
      if (words.size() == 5 && words[1] == "list") {
        const auto lengthType = plyType(words[2]);
        if (!lengthType || lengthType->kind == 'F' || !plyType(words[3])) {
          fail(path, where + ": bad list property types '" + words[2] + " " + words[3] + "'");
        }
        element.minBytes += lengthType->size;
        element.values += 1;
        element.lists.push_back(words[4]);
      } else if (words.size() == 3) {
        const auto type = plyType(words[1]);
        if (!type) {
          fail(path, where + ": unknown property type '" + words[1] + "'");
        }
        element.minBytes += type->size;
        element.values += 1;
        element.scalars.push_back({words[2], type->kind, type->size, 1});
      } else {
        fail(path, where + ": malformed property line");
      }
    } else {
      fail(path, where + ": unknown header keyword '" + words[0].substr(0, 40) + "'");
    }
  }

  if (info.encoding.empty()) {
    fail(path, "header has no 'format' line");
  }
  const auto vertex =
      std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) {
    fail(path, "has no 'vertex' element: not a point cloud");
  }
  if (!vertex->lists.empty()) {
    fail(path, "vertex property '" + vertex->lists.front() + "' is a list; per-vertex lists are not supported");
  }
  if (vertex->scalars.size() > limits.maxFields) {
    fail(path, "vertex has " + std::to_string(vertex->scalars.size()) + " properties, more than the limit of " +
                   std::to_string(limits.maxFields));
  }
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find_if(vertex->scalars.begin(), vertex->scalars.end(),
                                 [&](const FieldInfo& f) { return f.name == axis; });
    if (it == vertex->scalars.end()) {
      fail(path, std::string("vertex has no '") + axis + "' property: not a point cloud with coordinates");
    }
    if (it->type != 'F') {
      fail(path, std::string("vertex property '") + axis + "' must be float or double");
    }
  }
  if (const auto problem = colorLayoutProblem(vertex->scalars)) {
    fail(path, *problem);
  }
  if (vertex->count > limits.maxPoints) {
    fail(path, "header claims " + std::to_string(vertex->count) + " vertices, more than the limit of " +
                   std::to_string(limits.maxPoints));
  }
  for (auto e = elements.begin(); e != vertex; ++e) {
    info.asciiLinesBeforePoints += e->count;
  }
  info.fields = vertex->scalars;
  info.points = vertex->count;
  info.width = vertex->count;
  info.height = 1;

  const std::uint64_t available = info.fileSize - info.dataOffset;
  std::uint64_t minimum = 0;
  for (const Element& e : elements) {
    const bool binary = info.encoding != "ascii";
    const std::uint64_t perItem = binary ? e.minBytes : 2 * e.values;  // ascii: a digit and a separator
    if (perItem != 0 && e.count > (std::uint64_t{1} << 62U) / perItem) {
      fail(path, "element '" + e.name + "' count " + std::to_string(e.count) + " is absurdly large");
    }
    minimum += e.count * perItem;
  }
  if (info.encoding == "ascii" && minimum > 0) {
    minimum -= 1;
  }
  if (available < minimum) {
    fail(path, "truncated: the header's elements need at least " + std::to_string(minimum) +
                   " bytes of data, the file has " + std::to_string(available));
  }
  return info;
}

}  // namespace pomeseg::io
