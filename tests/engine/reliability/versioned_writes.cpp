#include "tests/engine/reliability/versioned_writes.h"

#include "engine/annotation/label_project.h"
#include "engine/batch/batch_folder.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/cloud_writer.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace pomeseg::test {
namespace {

constexpr std::size_t kPoints = 60'000;  // a few milliseconds per write, so kills land inside writes

/// A cloud whose every point says `version` (x = version, y = the index).
core::PointCloud versionCloud(int version) {
  core::PointCloud cloud;
  cloud.points.reserve(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i) {
    cloud.points.emplace_back(static_cast<float>(version), static_cast<float>(i) * 1e-4F, 0.5F);
    cloud.colors.push_back({static_cast<std::uint8_t>(version), 10, 20});
  }
  cloud.width = static_cast<std::uint32_t>(kPoints);
  return cloud;
}

core::PointLabels versionLabels(int version) {
  core::PointLabels labels = core::PointLabels::unlabelled(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i) {
    labels.classes[i] = static_cast<std::uint16_t>(version);
    labels.instances[i] = static_cast<std::uint16_t>(i % 7);
  }
  return labels;
}

/// The one version every element says, or an error naming the first that disagrees.
template <typename Get>
int sameEverywhere(std::size_t n, const Get& get, const std::string& what) {
  if (n == 0) {
    throw std::runtime_error(what + ": empty");
  }
  const int first = get(0);
  for (std::size_t i = 1; i < n; ++i) {
    if (get(i) != first) {
      throw std::runtime_error(what + ": element " + std::to_string(i) + " says version " + std::to_string(get(i)) +
                               ", element 0 says " + std::to_string(first));
    }
  }
  return first;
}

}  // namespace

const std::vector<std::string>& writeKinds() {
  static const std::vector<std::string> kinds = {"json", "cloud-pcd", "cloud-ply", "labels", "project", "batch-record"};
  return kinds;
}

void writeVersion(const std::string& kind, const std::filesystem::path& folder, int version) {
  if (kind == "json") {
    io::writeJsonFile(folder / "doc.json",
                      {{"version", version}, {"payload", std::string(400'000, static_cast<char>('a' + version))}});
  } else if (kind == "cloud-pcd") {
    io::writeCloud(folder / "map.pcd", versionCloud(version));
  } else if (kind == "cloud-ply") {
    io::writeCloud(folder / "map.ply", versionCloud(version), io::CloudEncoding::Binary);
  } else if (kind == "labels") {
    io::writeSemanticKittiLabels(folder / "scan.label", versionLabels(version));
  } else if (kind == "project") {
    annotation::LabelProject project;
    project.cloud = versionCloud(version);
    project.labels = versionLabels(version);
    project.suggestions = versionLabels(version);
    project.suggestions->entropy.assign(kPoints, 0.25F * static_cast<float>(version));
    project.currentClass = static_cast<std::uint16_t>(version);
    annotation::writeLabelProject(folder / "p.pomeseg", project);
  } else if (kind == "batch-record") {
    batch::BatchRecord record;
    record.manifest = folder / ("manifest-" + std::to_string(version) + ".json");
    record.baseConfig = {{"version", version}, {"payload", std::string(200'000, 'x')}};
    batch::writeBatchRecord(folder, record);
  } else {
    throw std::invalid_argument("unknown write kind '" + kind + "'");
  }
}

int readVersion(const std::string& kind, const std::filesystem::path& folder) {
  if (kind == "json") {
    const nlohmann::json j = io::readJsonFile(folder / "doc.json");
    const int version = j.at("version").get<int>();
    if (j.at("payload").get<std::string>() != std::string(400'000, static_cast<char>('a' + version))) {
      throw std::runtime_error("doc.json: the payload is not version " + std::to_string(version) + "'s");
    }
    return version;
  }
  if (kind == "cloud-pcd" || kind == "cloud-ply") {
    const auto loaded = io::readCloud(folder / (kind == "cloud-pcd" ? "map.pcd" : "map.ply"));
    if (loaded.cloud.size() != kPoints) {
      throw std::runtime_error("the cloud has " + std::to_string(loaded.cloud.size()) + " points");
    }
    return sameEverywhere(
        kPoints, [&](std::size_t i) { return static_cast<int>(loaded.cloud.points[i].x()); }, "cloud");
  }
  if (kind == "labels") {
    const core::PointLabels labels =
        io::readSemanticKittiLabels(folder / "scan.label", kPoints, core::ClassTable::standard());
    return sameEverywhere(
        kPoints, [&](std::size_t i) { return static_cast<int>(labels.classes[i]); }, "labels");
  }
  if (kind == "project") {
    const annotation::LabelProject project = annotation::readLabelProject(folder / "p.pomeseg");
    const int version = project.currentClass;  // from the JSON
    const int cloud = sameEverywhere(
        project.cloud.size(), [&](std::size_t i) { return static_cast<int>(project.cloud.points[i].x()); }, "cloud");
    const int labels = sameEverywhere(
        project.labels.size(), [&](std::size_t i) { return static_cast<int>(project.labels.classes[i]); }, "labels");
    const int suggested = sameEverywhere(
        project.suggestions->size(), [&](std::size_t i) { return static_cast<int>(project.suggestions->classes[i]); },
        "suggestions");
    if (cloud != version || labels != version || suggested != version) {
      throw std::runtime_error("a mixed project: JSON " + std::to_string(version) + ", cloud " + std::to_string(cloud) +
                               ", labels " + std::to_string(labels) + ", suggestions " + std::to_string(suggested));
    }
    return version;
  }
  if (kind == "batch-record") {
    const batch::BatchRecord record = batch::readBatchRecord(folder);
    const int version = record.baseConfig.at("version").get<int>();
    if (record.manifest.filename() != "manifest-" + std::to_string(version) + ".json") {
      throw std::runtime_error("batch.json: manifest and config disagree");
    }
    return version;
  }
  throw std::invalid_argument("unknown write kind '" + kind + "'");
}

}  // namespace pomeseg::test
