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
  std::vector<int> partApple;
  std::vector<float> partEntropy;
  try {
    for (const auto& p : seg["parts"]) {
      partApple.push_back(p.value("apple", -1));
      partEntropy.push_back(static_cast<float>(p.value("entropy", 0.0)));
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(segPath.string(), std::string("malformed part: ") + e.what());
  }
  const std::size_t n = map.cloud.size();
  std::vector<std::int32_t> pointPart(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const long p = fieldValue(*part, i);
    if (p >= 0 && static_cast<std::size_t>(p) >= partApple.size()) {
      throw core::InputError(mapPath.string(), "point " + std::to_string(i) + " is in part " + std::to_string(p) +
                                                   ", but segmentation.json has " + std::to_string(partApple.size()) +
                                                   " parts");
    }
    pointPart[i] = static_cast<std::int32_t>(std::max(-1L, p));
  }
  (void)classId(table, "apple", segPath);  // the table must have both classes
  (void)classId(table, "background", segPath);
  RunLabels out;
  out.labels = labelsFromParts(pointPart, partApple, partEntropy, table);
  out.pointPart = std::move(pointPart);
  out.map = withoutRunFields(std::move(map.cloud));
  return out;
}

core::PointLabels labelsFromParts(const std::vector<std::int32_t>& pointPart, const std::vector<int>& partApple,
                                  const std::vector<float>& partEntropy, const core::ClassTable& table) {
  const std::uint16_t apple = classId(table, "apple", "the class table");
  const std::uint16_t background = classId(table, "background", "the class table");
  const std::size_t n = pointPart.size();
  core::PointLabels labels = core::PointLabels::unlabelled(n);
  labels.entropy.assign(n, 0.0F);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = pointPart[i];
    if (p < 0 || static_cast<std::size_t>(p) >= partApple.size()) {
      continue;
    }
    const int a = partApple[static_cast<std::size_t>(p)];
    if (a >= 0 && a < 65535) {
      labels.classes[i] = apple;
      labels.instances[i] = static_cast<std::uint16_t>(a + 1);
    } else {
      labels.classes[i] = background;
    }
    const float e = static_cast<std::size_t>(p) < partEntropy.size() ? partEntropy[static_cast<std::size_t>(p)] : 0.0F;
    labels.entropy[i] = std::isfinite(e) ? std::max(0.0F, e) : 0.0F;
  }
  return labels;
}

core::PointCloud runMap(const std::filesystem::path& run, const std::string& mapFile) {
  return withoutRunFields(io::readCloud(run / mapFile).cloud);
}

std::optional<core::PointLabels> simulatedGroundTruth(const std::filesystem::path& run,
                                                      const std::filesystem::path& sceneGroundTruth,
                                                      const core::ClassTable& table, const std::string& mapFile) {
  const std::filesystem::path mapPath = run / mapFile;
  const io::LoadedCloud map = io::readCloud(mapPath);
  const core::ScalarField* label = map.cloud.field("label");
  if (label == nullptr) {
    return std::nullopt;
  }
  const nlohmann::json gt = io::readJsonFile(sceneGroundTruth);
  // The simulator's class names onto the table's.
  const std::map<std::string, std::string> names{
      {"apple", "apple"},  {"leaf", "leaf"},       {"branch", "branch"},        {"post", "trellis"},
      {"wire", "trellis"}, {"trellis", "trellis"}, {"background", "background"}};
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
