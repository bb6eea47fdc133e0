#include "engine/annotation/label_project.h"

#include "engine/core/error.h"
#include "engine/io/folder_confinement.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace pomeseg::annotation {
namespace {

constexpr const char* kFormat = "pomeseg-label-project";
constexpr int kVersion = 1;

std::filesystem::path besides(const std::filesystem::path& project, const std::string& suffix) {
  return project.parent_path() / (project.stem().string() + suffix);
}

/// The folder `path` lies in ("." for a bare name).
std::filesystem::path folderOf(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

/// A data file of generation `generation`: NAME.cloud.<g>.pcd, NAME.suggestions.<g>.label.
std::filesystem::path dataFile(const std::filesystem::path& project, const std::string& kind,
                               const std::string& extension, std::uint64_t generation) {
  return besides(project, kind + "." + std::to_string(generation) + extension);
}

/// The generation the project at `path` was saved with (0: none, unreadable or an older project).
std::uint64_t savedGeneration(const std::filesystem::path& path) {
  try {
    const nlohmann::json j = io::readJsonFile(path);
    return j.is_object() ? j.value("generation", std::uint64_t{0}) : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

/// Whether `name` is one of the project `stem`'s data files of any generation, or its files from before generations.
bool isDataFileOf(const std::string& stem, const std::string& name) {
  const std::array<std::pair<std::string, std::string>, 2> kinds{{{".cloud", ".pcd"}, {".suggestions", ".label"}}};
  for (const auto& [kind, extension] : kinds) {
    const std::string head = stem + kind;
    if (name.size() < head.size() + extension.size() || !name.starts_with(head) || !name.ends_with(extension)) {
      continue;
    }
    const std::string middle = name.substr(head.size(), name.size() - head.size() - extension.size());
    if (middle.empty()) {
      return true;  // NAME.cloud.pcd, NAME.suggestions.label
    }
    if (middle.size() > 1 && middle[0] == '.' &&
        std::all_of(middle.begin() + 1, middle.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return true;  // NAME.cloud.<generation>.pcd
    }
  }
  return false;
}

/// Removes the project's data files that `keep` does not name (earlier generations); errors are ignored.
void removeStaleDataFiles(const std::filesystem::path& path, const std::vector<std::string>& keep) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folderOf(path), ec)) {
    const std::string name = entry.path().filename().string();
    if (isDataFileOf(path.stem().string(), name) && std::find(keep.begin(), keep.end(), name) == keep.end()) {
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

/// `name` as a file beside `project`: a plain file name, no path, and not a link leading out of the folder (a link to
/// another file right beside it is fine). A project may come from someone else, so what it names must stay beside it.
std::filesystem::path fileBeside(const std::filesystem::path& project, const std::string& name) {
  const std::filesystem::path relative(name);
  if (name.empty() || relative.is_absolute() || relative.has_parent_path() || name == "." || name == "..") {
    throw core::InputError(project.string(), "names '" + name + "', which is not a file beside the project");
  }
  const std::filesystem::path file = folderOf(project) / relative;
  const auto resolved = io::resolvedInside(folderOf(project), file);
  if (!resolved || resolved->has_parent_path()) {
    throw core::InputError(project.string(), "names '" + name + "', a link to a file outside the project's folder");
  }
  return file;
}

}  // namespace

void writeLabelProject(const std::filesystem::path& path, const LabelProject& project) {
  if (const auto problem = io::labelProblem(project.labels, project.cloud.size(), project.classes)) {
    throw core::InputError(path.string(), "labels: " + *problem);
  }
  if (project.suggestions) {
    if (const auto problem = io::labelProblem(*project.suggestions, project.cloud.size(), project.classes)) {
      throw core::InputError(path.string(), "suggestions: " + *problem);
    }
  }
  // The data files of each save get names of their own (NAME.cloud.<generation>.pcd), and the JSON, written last,
  // names them: a save killed at any moment leaves the previous JSON naming the previous, untouched data files.
  std::uint64_t generation = savedGeneration(path) + 1;
  while (std::filesystem::exists(dataFile(path, ".cloud", ".pcd", generation)) ||
         std::filesystem::exists(dataFile(path, ".suggestions", ".label", generation))) {
    ++generation;  // left by a save that was killed before its JSON
  }
  const std::filesystem::path cloudFile = dataFile(path, ".cloud", ".pcd", generation);
  const std::filesystem::path suggestionsFile = dataFile(path, ".suggestions", ".label", generation);
  core::PointLabels stored = project.labels;
  stored.entropy.clear();
  if (project.suggestions) {
    stored.entropy = project.suggestions->entropy;
    io::writeSemanticKittiLabels(suggestionsFile, *project.suggestions);
  }
  io::writeLabelledCloud(cloudFile, project.cloud, stored, io::CloudEncoding::Binary);
  nlohmann::json j{{"format", kFormat},
                   {"version", kVersion},
                   {"generation", generation},
                   {"points", project.cloud.size()},
                   {"cloud", cloudFile.filename().string()},
                   {"source", project.source},
                   {"current_class", project.currentClass},
                   {"current_instance", project.currentInstance},
                   {"classes", io::classTableJson(project.classes)["classes"]}};
  std::vector<std::string> written{cloudFile.filename().string()};
  if (project.suggestions) {
    j["suggestions"] = suggestionsFile.filename().string();
    written.push_back(suggestionsFile.filename().string());
  }
  io::writeJsonFile(path, j);
  removeStaleDataFiles(path, written);
}

LabelProject readLabelProject(const std::filesystem::path& path) {
  const nlohmann::json j = io::readJsonFile(path);
  // (A "format" that is not a string would make nlohmann's value() throw its own type error: found by folder_fuzzer.)
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kFormat) {
    throw core::InputError(path.string(), std::string("not a pomeseg label project (format is not '") + kFormat + "')");
  }
  LabelProject project;
  try {
    if (const auto version = io::integerIn(j.at("version"), 1, 1'000'000, path.string(), "version");
        version > kVersion) {
      throw core::InputError(path.string(), "written by a newer pomeseg (version " + std::to_string(version) + ")");
    }
    project.classes = io::classTableFromJson(j, path.string());
    const std::filesystem::path cloudFile = fileBeside(path, j.at("cloud").get<std::string>());
    io::LabelledCloud labelled = io::readLabelledCloud(cloudFile, project.classes);
    const auto points = static_cast<std::size_t>(
        io::integerIn(j.at("points"), 0, std::numeric_limits<std::int64_t>::max(), path.string(), "points"));
    if (labelled.cloud.size() != points) {
      throw core::InputError(cloudFile.string(), "has " + std::to_string(labelled.cloud.size()) +
                                                     " points, the project says " + std::to_string(points));
    }
    project.cloud = std::move(labelled.cloud);
    project.labels = std::move(labelled.labels);
    if (j.contains("suggestions")) {
      const std::filesystem::path file = fileBeside(path, j.at("suggestions").get<std::string>());
      core::PointLabels suggestions = io::readSemanticKittiLabels(file, project.cloud.size(), project.classes);
      suggestions.entropy = project.labels.entropy;
      project.suggestions = std::move(suggestions);
    }
    project.labels.entropy.clear();
    project.source = j.value("source", std::string());
    project.currentClass = j.value("current_class", std::uint16_t{0});
    project.currentInstance = j.value("current_instance", std::uint16_t{0});
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(path.string(), std::string("malformed project: ") + e.what());
  }
  return project;
}

}  // namespace pomeseg::annotation
