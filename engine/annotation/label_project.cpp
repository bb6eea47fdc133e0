#include "engine/annotation/label_project.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

namespace pomeseg::annotation {
namespace {

constexpr const char* kFormat = "pomeseg-label-project";
constexpr int kVersion = 1;

std::filesystem::path besides(const std::filesystem::path& project, const std::string& suffix) {
  return project.parent_path() / (project.stem().string() + suffix);
}

}  // namespace

void writeLabelProject(const std::filesystem::path& path, const LabelProject& project) {
  if (const auto problem = io::labelProblem(project.labels, project.cloud.size(), project.classes)) {
    throw core::InputError(path.string(), "labels: " + *problem);
  }
  const std::filesystem::path cloudFile = besides(path, ".cloud.pcd");
  const std::filesystem::path suggestionsFile = besides(path, ".suggestions.label");
  core::PointLabels stored = project.labels;
  stored.entropy.clear();
  if (project.suggestions) {
    if (const auto problem = io::labelProblem(*project.suggestions, project.cloud.size(), project.classes)) {
      throw core::InputError(path.string(), "suggestions: " + *problem);
    }
    stored.entropy = project.suggestions->entropy;
    io::writeSemanticKittiLabels(suggestionsFile, *project.suggestions);
  }
  io::writeLabelledCloud(cloudFile, project.cloud, stored, io::CloudEncoding::Binary);
  nlohmann::json j{{"format", kFormat},
                   {"version", kVersion},
                   {"points", project.cloud.size()},
                   {"cloud", cloudFile.filename().string()},
                   {"source", project.source},
                   {"current_class", project.currentClass},
                   {"current_instance", project.currentInstance},
                   {"classes", io::classTableJson(project.classes)["classes"]}};
  if (project.suggestions) {
    j["suggestions"] = suggestionsFile.filename().string();
  }
  io::writeJsonFile(path, j);
}

LabelProject readLabelProject(const std::filesystem::path& path) {
  const nlohmann::json j = io::readJsonFile(path);
  if (!j.is_object() || j.value("format", std::string()) != kFormat) {
    throw core::InputError(path.string(), std::string("not a pomeseg label project (format is not '") + kFormat + "')");
  }
  LabelProject project;
  try {
    if (j.at("version").get<int>() > kVersion) {
      throw core::InputError(path.string(),
                             "written by a newer pomeseg (version " + std::to_string(j.at("version").get<int>()) + ")");
    }
    project.classes = io::classTableFromJson(j, path.string());
    const std::filesystem::path cloudFile = path.parent_path() / j.at("cloud").get<std::string>();
    io::LabelledCloud labelled = io::readLabelledCloud(cloudFile, project.classes);
    const auto points = j.at("points").get<std::size_t>();
    if (labelled.cloud.size() != points) {
      throw core::InputError(cloudFile.string(), "has " + std::to_string(labelled.cloud.size()) +
                                                     " points, the project says " + std::to_string(points));
    }
    project.cloud = std::move(labelled.cloud);
    project.labels = std::move(labelled.labels);
    if (j.contains("suggestions")) {
      const std::filesystem::path file = path.parent_path() / j.at("suggestions").get<std::string>();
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
