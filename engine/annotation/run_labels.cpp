#include "engine/annotation/run_labels.h"

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

namespace pomeseg::annotation {
namespace {

std::uint16_t classId(const core::ClassTable& table, const std::string& name, const std::filesystem::path& subject) {
  const core::ClassTable::Entry* e = table.find(name);
  if (e == nullptr) {
    throw core::InputError(subject.string(), "the class table has no class '" + name + "'");
  }
  return e->id;
}

long fieldValue(const core::ScalarField& f, std::size_t i) {
  const float v = f.values[i];
  return std::isfinite(v) ? std::lround(v) : -1;
}

core::PointCloud withoutRunFields(core::PointCloud cloud) {
  std::erase_if(cloud.fields, [](const core::ScalarField& f) {
    return f.name == "label" || f.name == "part" || f.name == "view" || f.name == "object";
  });
  return cloud;
}

}  // namespace

RunLabels pointEstimateLabels(const std::filesystem::path& run, const core::ClassTable& table) {
  const std::filesystem::path mapPath = run / "map.pcd";
  const std::filesystem::path segPath = run / "segmentation.json";
  io::LoadedCloud map = io::readCloud(mapPath);
  const nlohmann::json seg = io::readJsonFile(segPath);
  const core::ScalarField* part = map.cloud.field("part");
  if (part == nullptr) {
    throw core::InputError(mapPath.string(), "has no 'part' field: not the map of a pomeseg run");
  }
  if (!seg.contains("parts") || !seg["parts"].is_array()) {
    throw core::InputError(segPath.string(), "has no 'parts' list");
  }
  struct PartLabel {
    int apple = -1;
    float entropy = 0.0F;
  };
  std::vector<PartLabel> parts;
  try {
    for (const auto& p : seg["parts"]) {
      parts.push_back({p.value("apple", -1), static_cast<float>(p.value("entropy", 0.0))});
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(segPath.string(), std::string("malformed part: ") + e.what());
  }
  const std::uint16_t apple = classId(table, "apple", segPath);
  const std::uint16_t background = classId(table, "background", segPath);
  RunLabels out;
  const std::size_t n = map.cloud.size();
  out.labels = core::PointLabels::unlabelled(n);
  out.labels.entropy.assign(n, 0.0F);
  for (std::size_t i = 0; i < n; ++i) {
    const long p = fieldValue(*part, i);
    if (p < 0) {
      continue;
    }
    if (static_cast<std::size_t>(p) >= parts.size()) {
      throw core::InputError(mapPath.string(), "point " + std::to_string(i) + " is in part " + std::to_string(p) +
                                                   ", but segmentation.json has " + std::to_string(parts.size()) +
                                                   " parts");
    }
    const PartLabel& pl = parts[static_cast<std::size_t>(p)];
    if (pl.apple >= 0 && pl.apple < 65535) {
      out.labels.classes[i] = apple;
      out.labels.instances[i] = static_cast<std::uint16_t>(pl.apple + 1);
    } else {
      out.labels.classes[i] = background;
    }
    out.labels.entropy[i] = std::isfinite(pl.entropy) ? std::max(0.0F, pl.entropy) : 0.0F;
  }
  out.map = withoutRunFields(std::move(map.cloud));
  return out;
}

std::optional<core::PointLabels> simulatedGroundTruth(const std::filesystem::path& run,
                                                      const std::filesystem::path& sceneGroundTruth,
                                                      const core::ClassTable& table) {
  const std::filesystem::path mapPath = run / "map.pcd";
  const io::LoadedCloud map = io::readCloud(mapPath);
  const core::ScalarField* label = map.cloud.field("label");
  if (label == nullptr) {
    return std::nullopt;
  }
  const nlohmann::json gt = io::readJsonFile(sceneGroundTruth);
  // The simulator's class names onto the table's.
  const std::map<std::string, std::string> names{{"apple", "apple"},   {"leaf", "leaf"},      {"branch", "branch"},
                                                 {"post", "trellis"},  {"wire", "trellis"},   {"trellis", "trellis"},
                                                 {"background", "background"}};
  std::map<long, std::pair<std::uint16_t, bool>> instanceClass;  // id -> (class, is a thing)
  if (!gt.contains("instances") || !gt["instances"].is_array()) {
    throw core::InputError(sceneGroundTruth.string(), "has no 'instances' list (not a simulated scene's ground truth)");
  }
  for (const auto& i : gt["instances"]) {
    const std::string cls = i.value("class", std::string());
    const auto mapped = names.find(cls);
    const std::uint16_t id = classId(table, mapped == names.end() ? "background" : mapped->second, sceneGroundTruth);
    const core::ClassTable::Entry* entry = table.find(id);
    instanceClass[i.value("id", -1L)] = {id, entry != nullptr && entry->things};
  }
  const std::uint16_t background = classId(table, "background", sceneGroundTruth);
  core::PointLabels labels = core::PointLabels::unlabelled(map.cloud.size());
  for (std::size_t p = 0; p < map.cloud.size(); ++p) {
    const long id = fieldValue(*label, p);
    const auto it = instanceClass.find(id);
    if (it == instanceClass.end()) {
      labels.classes[p] = background;
      continue;
    }
    labels.classes[p] = it->second.first;
    labels.instances[p] = it->second.second && id > 0 && id < 65536 ? static_cast<std::uint16_t>(id) : 0;
  }
  return labels;
}

}  // namespace pomeseg::annotation
