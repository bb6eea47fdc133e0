#include "engine/io/label_files.h"

#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/io/atomic_file.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

namespace pomeseg::io {
namespace {

static_assert(std::endian::native == std::endian::little, "label files are little-endian; add byte swapping");

constexpr std::uintmax_t kMaxLabelFileBytes = 4ULL << 30U;  ///< 1 G points

std::uintmax_t fileSize(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::InputError(path.string(), std::filesystem::exists(path, ec) ? "is not a regular file" : "no such file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    throw core::InputError(path.string(), "cannot read its size: " + ec.message());
  }
  return size;
}

template <typename T>
std::vector<T> readWhole(const std::filesystem::path& path, std::uintmax_t bytes) {
  std::vector<T> values(bytes / sizeof(T));
  std::ifstream in(path, std::ios::binary);
  if (!in ||
      !in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)))) {
    throw core::InputError(path.string(), "cannot be read (truncated while reading?)");
  }
  return values;
}

template <typename T>
void writeWhole(const std::filesystem::path& path, const std::vector<T>& values) {
  replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)));
    out.flush();
    if (!out) {
      throw core::InputError(path.string(), "cannot write the file (disk full or no permission?)");
    }
  });
}

/// The values of an id field as uint16, or why not.
std::vector<std::uint16_t> idsOf(const core::ScalarField& field, const std::filesystem::path& path) {
  std::vector<std::uint16_t> ids(field.values.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const float v = field.values[i];
    if (!std::isfinite(v) || v < 0.0F || v > 65535.0F || v != std::floor(v)) {
      throw core::InputError(path.string(), "field '" + field.name + "' at point " + std::to_string(i) +
                                                " is not a whole number 0..65535 (" + std::to_string(v) + ")");
    }
    ids[i] = static_cast<std::uint16_t>(v);
  }
  return ids;
}

/// The names label fields go by in the files pomeseg reads and writes (a write replaces every one of them).
bool isLabelFieldName(const std::string& name) {
  for (const char* n : {kPcdClassField, kPcdInstanceField, kPlyClassField, kPlyInstanceField, kPlyEntropyField,
                        kEntropyField, "class", "instance", "scalar_label", "scalar_object"}) {
    if (name == n) {
      return true;
    }
  }
  return false;
}

core::ScalarField idField(const std::string& name, const std::vector<std::uint16_t>& ids) {
  core::ScalarField f{name, std::vector<float>(ids.begin(), ids.end()), core::ScalarField::Storage::UInt32};
  return f;
}

}  // namespace

std::optional<std::string> labelProblem(const core::PointLabels& labels, std::size_t points,
                                        const core::ClassTable& table) {
  if (!labels.valid()) {
    return "the class, instance and entropy lists differ in length";
  }
  if (labels.size() != points) {
    return "has " + std::to_string(labels.size()) + " labels but the cloud has " + std::to_string(points) + " points";
  }
  std::vector<bool> known(65536, false);
  for (const auto& e : table.entries) {
    known[e.id] = true;
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!known[labels.classes[i]]) {
      return "class id " + std::to_string(labels.classes[i]) + " at point " + std::to_string(i) +
             " is not in the class table";
    }
  }
  for (std::size_t i = 0; i < labels.entropy.size(); ++i) {
    if (!std::isfinite(labels.entropy[i]) || labels.entropy[i] < 0.0F) {
      return "entropy at point " + std::to_string(i) + " is not a non-negative number";
    }
  }
  return std::nullopt;
}

void writeSemanticKittiLabels(const std::filesystem::path& path, const core::PointLabels& labels) {
  if (!labels.valid()) {
    throw core::InputError(path.string(), "refusing to write inconsistent labels");
  }
  std::vector<std::uint32_t> packed(labels.size());
  for (std::size_t i = 0; i < packed.size(); ++i) {
    packed[i] =
        static_cast<std::uint32_t>(labels.classes[i]) | (static_cast<std::uint32_t>(labels.instances[i]) << 16U);
  }
  writeWhole(path, packed);
}

core::PointLabels readSemanticKittiLabels(const std::filesystem::path& path, std::size_t points,
                                          const core::ClassTable& table) {
  const std::uintmax_t bytes = fileSize(path);
  if (bytes % 4 != 0 || bytes > kMaxLabelFileBytes) {
    throw core::InputError(
        path.string(), "is " + std::to_string(bytes) + " bytes: not a SemanticKITTI label file (4 bytes per point)");
  }
  if (bytes / 4 != points) {
    throw core::InputError(path.string(), "has " + std::to_string(bytes / 4) + " labels but the cloud has " +
                                              std::to_string(points) + " points");
  }
  // The file's words, then a class and an instance per point.
  core::refuseAboveMemoryCeiling(2 * bytes, path.string(), "reading its " + std::to_string(bytes / 4) + " labels");
  const auto packed = readWhole<std::uint32_t>(path, bytes);
  core::PointLabels labels;
  labels.classes.resize(packed.size());
  labels.instances.resize(packed.size());
  for (std::size_t i = 0; i < packed.size(); ++i) {
    labels.classes[i] = static_cast<std::uint16_t>(packed[i] & 0xFFFFU);
    labels.instances[i] = static_cast<std::uint16_t>(packed[i] >> 16U);
  }
  if (const auto problem = labelProblem(labels, points, table)) {
    throw core::InputError(path.string(), *problem);
  }
  return labels;
}

void writeKittiBin(const std::filesystem::path& path, const core::PointCloud& cloud) {
  std::vector<float> values(cloud.size() * 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::copy_n(cloud.points[i].data(), 3, &values[4 * i]);
    if (cloud.hasColors()) {
      const auto& c = cloud.colors[i];
      values[4 * i + 3] = (0.2126F * c.r + 0.7152F * c.g + 0.0722F * c.b) / 255.0F;
    }
  }
  writeWhole(path, values);
}

core::PointCloud readKittiBin(const std::filesystem::path& path) {
  const std::uintmax_t bytes = fileSize(path);
  if (bytes == 0 || bytes % 16 != 0 || bytes > kMaxLabelFileBytes * 4) {
    throw core::InputError(path.string(), "is " + std::to_string(bytes) +
                                              " bytes: not a KITTI point file (16 bytes per point: x y z intensity)");
  }
  // The file's floats, then a point and an intensity per point (as many bytes again).
  core::refuseAboveMemoryCeiling(2 * bytes, path.string(), "reading its " + std::to_string(bytes / 16) + " points");
  const auto values = readWhole<float>(path, bytes);
  core::PointCloud cloud;
  const std::size_t n = values.size() / 4;
  cloud.points.resize(n);
  core::ScalarField intensity{"intensity", std::vector<float>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points[i] = Eigen::Vector3f(values[4 * i], values[4 * i + 1], values[4 * i + 2]);
    intensity.values[i] = values[4 * i + 3];
  }
  cloud.fields.push_back(std::move(intensity));
  cloud.width = static_cast<std::uint32_t>(n);
  return cloud;
}

void writeLabelledCloud(const std::filesystem::path& path, const core::PointCloud& cloud,
                        const core::PointLabels& labels, CloudEncoding encoding) {
  if (!labels.valid() || labels.size() != cloud.size()) {
    throw core::InputError(path.string(), "refusing to write: " + std::to_string(labels.size()) + " labels for " +
                                              std::to_string(cloud.size()) + " points");
  }
  const bool ply = formatFromPath(path) == CloudFormat::Ply;
  const std::string classField = ply ? kPlyClassField : kPcdClassField;
  const std::string instanceField = ply ? kPlyInstanceField : kPcdInstanceField;
  const std::string entropyField = ply ? kPlyEntropyField : kEntropyField;
  core::PointCloud out = cloud;
  if (!out.isOrganized()) {
    out.width = static_cast<std::uint32_t>(out.size());  // an unorganised cloud built in memory may not say its width
  }
  std::erase_if(out.fields, [&](const core::ScalarField& f) { return isLabelFieldName(f.name); });
  out.fields.push_back(idField(classField, labels.classes));
  out.fields.push_back(idField(instanceField, labels.instances));
  if (!labels.entropy.empty()) {
    out.fields.push_back({entropyField, labels.entropy});
  }
  writeCloud(path, out, encoding);
}

LabelledCloud readLabelledCloud(const std::filesystem::path& path, const core::ClassTable& table, bool keepNonFinite) {
  CloudReadOptions options;
  options.keepNonFinite = keepNonFinite;
  LoadedCloud loaded = readCloud(path, options);
  LabelledCloud result;
  result.cloud = std::move(loaded.cloud);
  // The first field present among `names` (in that order of preference); every other one of them is dropped too.
  const auto take = [&](std::initializer_list<const char*> names) -> std::optional<core::ScalarField> {
    std::optional<core::ScalarField> found;
    for (const char* name : names) {
      for (auto it = result.cloud.fields.begin(); it != result.cloud.fields.end(); ++it) {
        if (it->name == name) {
          if (!found) {
            found = std::move(*it);
          }
          result.cloud.fields.erase(it);
          break;
        }
      }
    }
    return found;
  };
  const auto classes = take({kPcdClassField, "class", kPlyClassField, "scalar_label"});
  const auto instances = take({kPcdInstanceField, "instance", kPlyInstanceField, "scalar_object"});
  const auto entropy = take({kEntropyField, kPlyEntropyField});
  result.labels = core::PointLabels::unlabelled(result.cloud.size());
  if (classes) {
    result.hadLabels = true;
    result.labels.classes = idsOf(*classes, path);
  }
  if (instances) {
    result.labels.instances = idsOf(*instances, path);
  }
  if (entropy) {
    result.labels.entropy = entropy->values;
  }
  if (const auto problem = labelProblem(result.labels, result.cloud.size(), table)) {
    throw core::InputError(path.string(), *problem);
  }
  return result;
}

core::ClassTable classTableFromJson(const nlohmann::json& j, const std::string& source) {
  core::ClassTable table;
  try {
    for (const auto& c : j.at("classes")) {
      core::ClassTable::Entry e;
      e.id = static_cast<std::uint16_t>(integerIn(c.at("id"), 0, 65535, source, "class id"));
      e.name = c.at("name").get<std::string>();
      const nlohmann::json& rgb = c.at("color");
      if (!rgb.is_array() || rgb.size() != 3) {
        throw core::InputError(source, "class '" + e.name + "': color must be [r, g, b] in 0..255");
      }
      const auto channel = [&](std::size_t k) {
        return static_cast<std::uint8_t>(integerIn(rgb[k], 0, 255, source, "class '" + e.name + "': a colour channel"));
      };
      e.color = {channel(0), channel(1), channel(2)};
      e.things = c.value("things", false);
      table.entries.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(source, std::string("not a class table: ") + e.what());
  }
  if (const auto problem = table.problem()) {
    throw core::InputError(source, *problem);
  }
  return table;
}

nlohmann::json classTableJson(const core::ClassTable& table) {
  nlohmann::json classes = nlohmann::json::array();
  for (const auto& e : table.entries) {
    classes.push_back(
        {{"id", e.id}, {"name", e.name}, {"color", {e.color.r, e.color.g, e.color.b}}, {"things", e.things}});
  }
  return nlohmann::json{{"format", "pomeseg-classes"}, {"classes", classes}};
}

core::ClassTable readClassTable(const std::filesystem::path& path) {
  return classTableFromJson(readJsonFile(path), path.string());
}

void writeClassTable(const std::filesystem::path& path, const core::ClassTable& table) {
  writeJsonFile(path, classTableJson(table));
}

}  // namespace pomeseg::io
