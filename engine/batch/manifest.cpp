#include "engine/batch/manifest.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <map>
#include <set>
#include <sstream>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxIdLength = 100;
const std::array<std::string, 8> kExportFormats = {"pcd",  "ply", "semantickitti", "json",
                                                   "coco", "voc", "yolo",          "masks"};
const std::set<std::string> kCsvColumns = {"id", "kind", "input", "steps", "gt", "seed", "views", "config"};

/// A row's problem: thrown while one row is read, caught by the row loop.
struct RowError {
  std::string message;
};

[[noreturn]] void rowError(std::string message) {
  throw RowError{std::move(message)};
}

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

std::vector<std::string> splitOn(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) {
    parts.push_back(trim(part));
  }
  if (!text.empty() && text.back() == separator) {
    parts.emplace_back();
  }
  return parts;
}

/// One CSV record (RFC 4180 quoting); `pos` moves past it. Throws RowError on an unterminated quote.
std::vector<std::string> readCsvRecord(const std::string& text, std::size_t& pos) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  bool wasQuoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"' && pos < text.size() && text[pos] == '"') {
        field += '"';
        ++pos;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      quoted = true;
      wasQuoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(wasQuoted ? field : trim(field));
      field.clear();
      wasQuoted = false;
    } else if (c == '\n') {
      break;
    } else {
      field += c;
    }
  }
  if (quoted) {
    // Skip to the end of the file: the rest cannot be told apart from the open quote.
    rowError("a quoted field is not closed");
  }
  fields.push_back(wasQuoted ? field : trim(field));
  return fields;
}

bool validId(const std::string& id) {
  return !id.empty() && id.size() <= kMaxIdLength && id.front() != '.' &&
         std::all_of(id.begin(), id.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '-' || c == '_' || c == '.'; });
}

fs::path resolvePath(const std::string& text, const fs::path& base) {
  const fs::path path(text);
  return (path.is_absolute() ? path : base / path).lexically_normal();
}

std::optional<InputKind> kindFromName(const std::string& name) {
  static const std::map<std::string, InputKind> kinds = {{"session", InputKind::Session},
                                                         {"bag", InputKind::Bag},
                                                         {"rgbd", InputKind::RgbdFrame},
                                                         {"cloud", InputKind::Cloud},
                                                         {"simulated", InputKind::Simulated}};
  const auto found = kinds.find(name);
  return found == kinds.end() ? std::nullopt : std::optional(found->second);
}

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// The kind a row leaves blank, from its input.
InputKind inferKind(const std::string& input, std::size_t inputParts) {
  if (input.rfind("preset:", 0) == 0) {
    return InputKind::Simulated;
  }
  if (inputParts >= 3) {
    return InputKind::RgbdFrame;
  }
  const std::string ext = lowerExtension(input);
  if (ext == ".bag") {
    return InputKind::Bag;
  }
  if (ext == ".pcd" || ext == ".ply") {
    return InputKind::Cloud;
  }
  return InputKind::Session;
}

BatchStep parseStep(const std::string& text) {
  if (text == "scan" || text == "segment") {
    return {BatchStep::Kind::Scan, {}};
  }
  if (text == "evaluate") {
    return {BatchStep::Kind::Evaluate, {}};
  }
  if (text.rfind("export:", 0) == 0) {
    const std::string format = text.substr(7);
    if (std::find(kExportFormats.begin(), kExportFormats.end(), format) == kExportFormats.end()) {
      rowError("unknown export format '" + format + "' (known: pcd, ply, semantickitti, json, coco, voc, yolo, masks)");
    }
    return {BatchStep::Kind::Export, format};
  }
  rowError("unknown step '" + text + "' (known: scan, evaluate, export:FORMAT)");
}

bool needsViews(const BatchStep& step) {
  return step.kind == BatchStep::Kind::Export &&
         (step.format == "coco" || step.format == "voc" || step.format == "yolo" || step.format == "masks");
}

template <typename Integer>
Integer parseInteger(const std::string& text, const std::string& what, Integer low, Integer high) {
  Integer value{};
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || value < low || value > high) {
    rowError(what + " '" + text + "' is not a whole number in [" + std::to_string(low) + ", " + std::to_string(high) +
             "]");
  }
  return value;
}

/// The fields of one row, as text, whatever the file format; parsed and checked by makeItem.
struct RowFields {
  std::string id;
  std::string kind;
  std::vector<std::string> input;  ///< one path, "preset:NAME", or colour / depth / intrinsics
  std::string pose;
  std::vector<std::string> steps;
  std::string gt;
  std::string seed;
  std::string views;
  json config = json::object();
};

BatchItem makeItem(const RowFields& fields, const fs::path& base) {
  BatchItem item;
  item.id = fields.id;
  if (!validId(item.id)) {
    rowError(item.id.empty() ? "no id"
                             : "id '" + item.id + "' must be 1-100 letters, digits, '-', '_' or '.' (not first)");
  }
  const std::string firstInput = fields.input.empty() ? std::string() : fields.input.front();
  if (firstInput.empty()) {
    rowError("no input");
  }
  if (fields.kind.empty()) {
    item.kind = inferKind(firstInput, fields.input.size());
  } else if (const auto kind = kindFromName(fields.kind)) {
    item.kind = *kind;
  } else {
    rowError("unknown kind '" + fields.kind + "' (known: session, bag, rgbd, cloud, simulated)");
  }

  if (item.kind == InputKind::Simulated) {
    item.preset = firstInput.rfind("preset:", 0) == 0 ? firstInput.substr(7) : firstInput;
    if (item.preset.empty()) {
      rowError("no preset name (input preset:NAME)");
    }
    item.views = fields.views.empty() ? 5 : parseInteger<int>(fields.views, "views", 1, 200);
  } else {
    if (!fields.views.empty()) {
      rowError("views applies to simulated items only");
    }
    const std::size_t wanted = item.kind == InputKind::RgbdFrame ? 3 : 1;
    if (fields.input.size() != wanted) {
      rowError(item.kind == InputKind::RgbdFrame
                   ? "an rgbd input is COLOR;DEPTH;INTRINSICS"
                   : "one input path expected, got " + std::to_string(fields.input.size()));
    }
    for (const std::string& text : fields.input) {
      const fs::path path = resolvePath(text, base);
      std::error_code error;
      if (!fs::exists(path, error)) {
        rowError("input " + path.string() + ": no such file or folder");
      }
      item.inputs.push_back(path);
    }
    if (item.kind == InputKind::Session && !fs::exists(item.inputs.front() / "session.json")) {
      rowError("input " + item.inputs.front().string() + " is not a session folder (no session.json)");
    }
    if ((item.kind == InputKind::Bag || item.kind == InputKind::Cloud) && fs::is_directory(item.inputs.front())) {
      rowError("input " + item.inputs.front().string() + " is a folder, not a " + kindName(item.kind) + " file");
    }
  }
  if (!fields.pose.empty() && item.kind != InputKind::RgbdFrame) {
    rowError("pose applies to rgbd items only");
  }
  item.rgbdPose = fields.pose;
  item.seed = fields.seed.empty() ? 1 : parseInteger<std::uint64_t>(fields.seed, "seed", 0, UINT64_MAX);

  if (!fields.gt.empty()) {
    item.groundTruth = resolvePath(fields.gt, base);
    if (!fs::is_regular_file(*item.groundTruth)) {
      rowError("ground truth " + item.groundTruth->string() + ": no such file");
    }
  } else if (item.kind == InputKind::Session && fs::is_regular_file(item.inputs.front() / "scene_gt.json")) {
    item.groundTruth = item.inputs.front() / "scene_gt.json";
  }

  std::set<std::string> seen;
  for (const std::string& text : fields.steps) {
    if (text.empty()) {
      continue;
    }
    if (!seen.insert(text).second) {
      rowError("step '" + text + "' is listed twice");
    }
    item.steps.push_back(parseStep(text));
  }
  if (item.steps.empty()) {
    item.steps.push_back({BatchStep::Kind::Scan, {}});
    if (item.groundTruth || item.kind == InputKind::Simulated) {
      item.steps.push_back({BatchStep::Kind::Evaluate, {}});
    }
  }
  if (item.steps.front().kind != BatchStep::Kind::Scan) {
    rowError("the first step must be scan (every other step reads its run)");
  }
  for (const BatchStep& step : item.steps) {
    if (step.kind == BatchStep::Kind::Scan && &step != &item.steps.front()) {
      rowError("scan is listed twice");
    }
    if (step.kind == BatchStep::Kind::Evaluate && !item.groundTruth && item.kind != InputKind::Simulated) {
      rowError("evaluate needs ground truth: a gt column, or a session with scene_gt.json");
    }
    if (needsViews(step) && (item.kind == InputKind::Cloud || item.kind == InputKind::RgbdFrame)) {
      rowError("export:" + step.format + " needs the views of a session (this item is a " + kindName(item.kind) + ")");
    }
  }
  if (!fields.config.is_object()) {
    rowError("config must be an object of settings");
  }
  item.configOverrides = fields.config;
  return item;
}

std::string jsonText(const json& value, const std::string& field) {
  if (value.is_null()) {
    return {};
  }
  if (value.is_string()) {
    return trim(value.get<std::string>());
  }
  if (value.is_number_unsigned() || value.is_number_integer()) {
    return value.dump();
  }
  rowError(field + " must be a string or a whole number");
}

void jsonRowFields(const json& entry, RowFields& fields) {
  if (!entry.is_object()) {
    rowError("an item must be a JSON object");
  }
  fields.id = jsonText(entry.value("id", json()), "id");
  for (const auto& [key, value] : entry.items()) {
    if (kCsvColumns.count(key) == 0) {
      rowError("unknown field '" + key + "' (known: id, kind, input, steps, gt, seed, views, config)");
    }
  }
  fields.kind = jsonText(entry.value("kind", json()), "kind");
  const json input = entry.value("input", json());
  if (input.is_object()) {
    for (const char* part : {"color", "depth", "intrinsics"}) {
      fields.input.push_back(jsonText(input.value(part, json()), std::string("input.") + part));
    }
    fields.pose = jsonText(input.value("pose", json()), "input.pose");
    if (fields.kind.empty()) {
      fields.kind = "rgbd";
    }
  } else {
    fields.input = splitOn(jsonText(input, "input"), ';');
  }
  const json steps = entry.value("steps", json());
  if (steps.is_array()) {
    for (const json& step : steps) {
      fields.steps.push_back(jsonText(step, "steps"));
    }
  } else {
    fields.steps = splitOn(jsonText(steps, "steps"), ';');
  }
  fields.gt = jsonText(entry.value("gt", json()), "gt");
  fields.seed = jsonText(entry.value("seed", json()), "seed");
  fields.views = jsonText(entry.value("views", json()), "views");
  fields.config = entry.value("config", json::object());
}

/// Reads rows with `next` (returns false at the end) into the manifest, one problem per bad row.
class ManifestBuilder {
 public:
  ManifestBuilder(const fs::path& file) : base_(file.parent_path()) { manifest_.file = file; }

  template <typename ReadRow>
  void add(std::size_t row, ReadRow&& read) {
    const std::size_t index = manifest_.rows++;
    RowFields fields;
    std::string id;
    try {
      read(fields);
      id = fields.id;
      if (const auto first = firstRow_.find(id); !id.empty() && first != firstRow_.end()) {
        rowError("duplicate id '" + id + "' (first on row " + std::to_string(first->second) + ")");
      }
      BatchItem item = makeItem(fields, base_);
      item.index = index;
      item.row = row;
      firstRow_.emplace(id, row);
      manifest_.items.push_back(std::move(item));
    } catch (const RowError& error) {
      id = fields.id;
      if (!id.empty() && firstRow_.count(id) == 0) {
        firstRow_.emplace(id, row);
      }
      manifest_.problems.push_back({index, row, id, error.message, manifest_.file});
    } catch (const core::InputError& error) {
      id = fields.id;
      manifest_.problems.push_back({index, row, id, error.what(), manifest_.file});
    } catch (const json::exception& error) {
      id = fields.id;
      manifest_.problems.push_back({index, row, id, std::string("malformed: ") + error.what(), manifest_.file});
    }
  }

  Manifest take() { return std::move(manifest_); }

 private:
  fs::path base_;
  Manifest manifest_;
  std::map<std::string, std::size_t> firstRow_;
};

Manifest parseCsv(const std::string& text, const fs::path& file) {
  ManifestBuilder builder(file);
  std::vector<std::string> header;
  std::size_t pos = 0;
  std::size_t line = 1;
  while (pos < text.size()) {
    const std::size_t start = pos;
    const std::size_t row = line;
    const std::size_t endOfLine = text.find('\n', start);
    const std::string firstLine =
        trim(text.substr(start, endOfLine == std::string::npos ? std::string::npos : endOfLine - start));
    if (firstLine.empty() || firstLine.front() == '#') {
      pos = endOfLine == std::string::npos ? text.size() : endOfLine + 1;
      ++line;
      continue;
    }
    std::vector<std::string> cells;
    std::optional<std::string> readError;
    try {
      cells = readCsvRecord(text, pos);
    } catch (const RowError& error) {
      readError = error.message;
      pos = text.size();
    }
    line += static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(start),
                                                text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    const std::string where = file.string() + ":" + std::to_string(row);
    if (header.empty()) {
      if (readError) {
        throw core::InputError(where, *readError);
      }
      for (const std::string& name : cells) {
        if (kCsvColumns.count(name) == 0) {
          throw core::InputError(
              where, "unknown column '" + name + "' (known: id, kind, input, steps, gt, seed, views, config)");
        }
      }
      if (std::find(cells.begin(), cells.end(), "id") == cells.end() ||
          std::find(cells.begin(), cells.end(), "input") == cells.end()) {
        throw core::InputError(where, "the header needs at least the columns id and input");
      }
      header = cells;
      continue;
    }
    builder.add(row, [&](RowFields& fields) {
      if (readError) {
        rowError(*readError);
      }
      for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) {
        if (header[c] == "id") {
          fields.id = cells[c];  // known before the checks, for the message
        }
      }
      if (cells.size() != header.size()) {
        throw RowError{"has " + std::to_string(cells.size()) + " fields, the header " + std::to_string(header.size())};
      }
      for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string& name = header[c];
        const std::string& cell = cells[c];
        if (name == "kind") {
          fields.kind = cell;
        } else if (name == "input") {
          fields.input = splitOn(cell, ';');
        } else if (name == "steps") {
          fields.steps = splitOn(cell, ';');
        } else if (name == "gt") {
          fields.gt = cell;
        } else if (name == "seed") {
          fields.seed = cell;
        } else if (name == "views") {
          fields.views = cell;
        } else if (name == "config") {
          try {
            fields.config = parseConfigCell(cell);
          } catch (const core::InputError& error) {
            throw RowError{error.what()};
          }
        }
      }
    });
  }
  if (header.empty()) {
    throw core::InputError(file.string(), "empty manifest (no header row)");
  }
  return builder.take();
}

Manifest parseJsonManifest(const std::string& text, const fs::path& file) {
  const json document = io::parseJson(text, file.string());
  const json* entries = &document;
  if (document.is_object()) {
    const auto format = document.find("format");
    if (format == document.end() || *format != "pomeseg-batch-manifest" || !document.contains("items")) {
      throw core::InputError(file.string(),
                             "not a batch manifest (expected {\"format\": \"pomeseg-batch-manifest\", "
                             "\"items\": [...]} or an array of items)");
    }
    entries = &document.at("items");
  }
  if (!entries->is_array()) {
    throw core::InputError(file.string(), "items must be an array");
  }
  ManifestBuilder builder(file);
  for (std::size_t i = 0; i < entries->size(); ++i) {
    builder.add(i + 1, [&](RowFields& fields) { jsonRowFields((*entries)[i], fields); });
  }
  return builder.take();
}

}  // namespace

std::string kindName(InputKind kind) {
  switch (kind) {
    case InputKind::Session:
      return "session";
    case InputKind::Bag:
      return "bag";
    case InputKind::RgbdFrame:
      return "rgbd";
    case InputKind::Cloud:
      return "cloud";
    case InputKind::Simulated:
      return "simulated";
  }
  return "unknown";
}

std::string BatchStep::name() const {
  switch (kind) {
    case Kind::Scan:
      return "scan";
    case Kind::Evaluate:
      return "evaluate";
    case Kind::Export:
      return "export:" + format;
  }
  return "unknown";
}

std::string ManifestProblem::line() const {
  const std::string where = file.filename().string() + (row > 0 ? ":" + std::to_string(row) : std::string());
  const std::string text = where + (id.empty() ? std::string() : " (item " + id + ")") + ": " + message;
  // A quoted CSV field may hold line breaks and control bytes: shown escaped, so the message stays one line.
  std::string shown;
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      shown += c == '\n'   ? std::string("\\n")
               : c == '\t' ? std::string("\\t")
               : c == '\r' ? std::string("\\r")
                           : std::string("\\x") + kHex[(static_cast<unsigned char>(c) >> 4U) & 15U] +
                                 kHex[static_cast<unsigned char>(c) & 15U];
    } else {
      shown += c;
    }
  }
  return shown;
}

json parseConfigCell(const std::string& cell) {
  json patch = json::object();
  for (const std::string& pair : splitOn(cell, ';')) {
    if (pair.empty()) {
      continue;
    }
    const auto equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw core::InputError("config '" + pair + "'", "expected key=value (e.g. segmentation.sweeps=60)");
    }
    const std::string key = trim(pair.substr(0, equals));
    const std::string valueText = trim(pair.substr(equals + 1));
    json value = json::parse(valueText, nullptr, false);
    if (value.is_discarded()) {
      value = valueText;
    }
    json* node = &patch;
    for (const std::string& part : splitOn(key, '.')) {
      if (part.empty()) {
        throw core::InputError("config '" + pair + "'", "empty key part");
      }
      if (!node->is_object() && !node->is_null()) {
        throw core::InputError("config '" + pair + "'", "'" + part + "' is set both as a value and as a section");
      }
      node = &(*node)[part];
    }
    *node = value;
  }
  return patch;
}

Manifest parseManifest(const std::string& text, const fs::path& file) {
  const std::string head = trim(text.substr(0, std::min<std::size_t>(text.size(), 64)));
  const bool isJson =
      lowerExtension(file) == ".json" || (!head.empty() && (head.front() == '{' || head.front() == '['));
  return isJson ? parseJsonManifest(text, file) : parseCsv(text, file);
}

Manifest readManifest(const fs::path& file) {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  return parseManifest(io::readTextFile(absolute), absolute);
}

}  // namespace pomeseg::batch
