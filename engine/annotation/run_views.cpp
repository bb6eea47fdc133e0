#include "engine/annotation/run_views.h"

#include "engine/annotation/instance_spheres.h"
#include "engine/annotation/run_labels.h"
#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/session/session_reader.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>

namespace pomeseg::annotation {

std::filesystem::path sessionOfRun(const std::filesystem::path& run, const std::filesystem::path& session) {
  if (!session.empty()) {
    return session;
  }
  const std::filesystem::path reportPath = run / "report.json";
  const nlohmann::json report = io::readJsonFile(reportPath);
  const auto input = report.find("input");
  if (input != report.end() && input->is_object() && input->contains("session") && (*input)["session"].is_string()) {
    return (*input)["session"].get<std::string>();
  }
  throw core::InputError(reportPath.string(),
                         "names no session (an active scan keeps its frames only with --save-session): give --session");
}

std::vector<std::pair<int, core::Pose>> runCameraPoses(const std::filesystem::path& run) {
  const std::filesystem::path reportPath = run / "report.json";
  const nlohmann::json report = io::readJsonFile(reportPath);
  if (!report.contains("views") || !report["views"].is_array()) {
    throw core::InputError(reportPath.string(), "has no 'views' list");
  }
  std::vector<std::pair<int, core::Pose>> poses;
  for (const auto& v : report["views"]) {
    if (!v.is_object() || !v.value("used", false)) {
      continue;
    }
    const int index = v.value("index", -1);
    const auto& pose =
        v.contains("registration") ? v["registration"].value("pose", nlohmann::json()) : nlohmann::json();
    std::array<double, 7> tum{};
    if (!pose.is_array() || pose.size() != 7) {
      throw core::InputError(reportPath.string(), "view " + std::to_string(index) + " has no registered pose");
    }
    for (std::size_t i = 0; i < 7; ++i) {
      tum[i] = pose[i].is_number() ? pose[i].get<double>() : NAN;
    }
    const std::optional<core::Pose> registered = core::fromTum(tum);
    if (!registered) {
      throw core::InputError(reportPath.string(), "view " + std::to_string(index) + " has a malformed pose");
    }
    poses.emplace_back(index, *registered);
  }
  return poses;
}

std::vector<CapturedView> runViews(const std::filesystem::path& run, const std::filesystem::path& sessionPath,
                                   std::vector<std::string>* colorFiles) {
  const std::vector<std::pair<int, core::Pose>> poses = runCameraPoses(run);
  const session::SessionReader session(sessionPath);
  std::vector<CapturedView> out;
  for (const auto& [index, pose] : poses) {
    std::size_t position = session.size();
    for (std::size_t i = 0; i < session.size(); ++i) {
      if (session.frames()[i].index == index) {
        position = i;
        break;
      }
    }
    if (position == session.size()) {
      throw core::InputError(sessionPath.string(), "has no frame " + std::to_string(index) + " (used by the run " +
                                                       run.string() + "): is it the run's session?");
    }
    session::Frame frame = session.readFrame(position);
    CapturedView view;
    view.index = index;
    view.depth = std::move(frame.depth);
    view.intrinsics = session.camera();
    view.pose = pose;
    if (colorFiles != nullptr) {
      colorFiles->push_back(frame.info.color);
    }
    out.push_back(std::move(view));
  }
  return out;
}

std::vector<InstanceShape> instanceShapes(const core::PointCloud& map, const core::PointLabels& labels,
                                          const core::ClassTable& table) {
  std::vector<InstanceShape> out;
  for (const InstanceSphere& s : fitInstanceSpheres(map, labels, table)) {
    out.push_back({s.instance, s.classId, s.centre, s.radius});
  }
  return out;
}

std::map<std::uint16_t, FruitAttributes> runFruitAttributes(const std::filesystem::path& run) {
  std::map<std::uint16_t, FruitAttributes> out;
  const std::filesystem::path path = run / "apples.json";
  if (!std::filesystem::exists(path)) {
    return out;
  }
  const nlohmann::json j = io::readJsonFile(path);
  const nlohmann::json& apples = j.is_object() ? j.value("apples", nlohmann::json::array()) : j;
  for (const auto& a : apples) {
    if (!a.is_object() || !a.contains("id") || !a["id"].is_number_integer()) {
      continue;
    }
    const long id = a["id"].get<long>();
    if (id < 0 || id >= 65535) {
      continue;
    }
    FruitAttributes f;
    f.diameterMm = a.value("diameter_mm", 2000.0 * a.value("radius", 0.0));
    if (a.contains("diameter_ci_mm") && a["diameter_ci_mm"].is_array() && a["diameter_ci_mm"].size() == 2) {
      f.diameterLowMm = a["diameter_ci_mm"][0].get<double>();
      f.diameterHighMm = a["diameter_ci_mm"][1].get<double>();
    }
    f.probability = a.value("probability", 1.0);
    if (const auto kind = a.find("intervals"); kind != a.end() && kind->is_string()) {
      f.intervals = kind->get<std::string>();
    }
    out[static_cast<std::uint16_t>(id + 1)] = f;
  }
  return out;
}

TrainingExport exportRunTrainingData(const std::filesystem::path& run, const std::filesystem::path& session,
                                     const std::optional<core::PointLabels>& labels, TrainingFormat format,
                                     const std::filesystem::path& out, const core::ClassTable& table,
                                     const core::Progress& progress, const std::stop_token& stop) {
  const auto start = std::chrono::steady_clock::now();
  RunLabels labelled = pointEstimateLabels(run, table);
  if (labels) {
    // Labels of map.pcd, or of map_full.pcd (the map before the colour filter: every surface the cameras saw).
    if (labels->size() != labelled.map.size() && std::filesystem::exists(run / "map_full.pcd")) {
      labelled.map = runMap(run, "map_full.pcd");
    }
    if (labels->size() != labelled.map.size() || !labels->valid()) {
      throw core::InputError("labels", "has " + std::to_string(labels->size()) + " labels for neither map of " +
                                           run.string() + " (map.pcd or map_full.pcd; the last has " +
                                           std::to_string(labelled.map.size()) + " points)");
    }
    labelled.labels = *labels;
  }
  TrainingExport result;
  result.session = sessionOfRun(run, session);
  progress.report(0.0, "reading the session's views");
  std::vector<std::string> colorFiles;
  const std::vector<CapturedView> views = runViews(run, result.session, &colorFiles);
  const std::vector<InstanceShape> shapes = instanceShapes(labelled.map, labelled.labels, table);
  const ViewMaskOptions options;
  const LabelledSurface surface(labelled.map, labelled.labels, options.surfaceTolerance);
  std::vector<TrainingView> training;
  for (std::size_t i = 0; i < views.size(); ++i) {
    core::throwIfStopRequested(stop);
    progress.report(0.1 + 0.8 * static_cast<double>(i) / static_cast<double>(views.size()),
                    "view " + std::to_string(i + 1) + " of " + std::to_string(views.size()));
    TrainingView t;
    t.imageFile = (result.session / colorFiles[i]).string();
    t.width = views[i].intrinsics.width;
    t.height = views[i].intrinsics.height;
    t.masks = propagateToView(surface, shapes, views[i], options, stop);
    result.instanceViews += t.masks.objects.size();
    training.push_back(std::move(t));
  }
  progress.report(0.9, "writing");
  result.files = writeTrainingData(out, format, training, runFruitAttributes(run), table);
  result.views = training.size();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "done");
  return result;
}

}  // namespace pomeseg::annotation
