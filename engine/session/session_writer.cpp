#include "engine/session/session_writer.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_io.h"

#include <cstdio>

namespace pomeseg::session {
namespace {

std::string frameName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", index);
  return name;
}

/// The pose in 17 significant digits, which read back to the same doubles: a replayed session starts registration
/// from exactly the poses the live scan used (with 9 decimals, ICP converged a few micrometres apart and the replayed
/// map differed from the live one by tens of points).
std::string tumLine(double stamp, const core::Pose& pose) {
  const auto t = core::toTum(pose);
  char line[512];
  std::snprintf(line, sizeof line, "%.6f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", stamp, t[0], t[1], t[2], t[3],
                t[4], t[5], t[6]);
  return line;
}

}  // namespace

SessionWriter::SessionWriter(std::filesystem::path directory, core::CameraIntrinsics camera, bool overwrite)
    : directory_(std::move(directory)), camera_(std::move(camera)) {
  if (const auto problem = camera_.problem()) {
    throw core::InputError(directory_.string(), "bad camera intrinsics: " + *problem);
  }
  std::error_code ec;
  if (std::filesystem::exists(directory_ / "session.json", ec) && !overwrite) {
    throw core::InputError(directory_.string(),
                           "already holds a session (session.json); choose another folder or overwrite");
  }
  if (std::filesystem::exists(directory_, ec) && !std::filesystem::is_directory(directory_, ec)) {
    throw core::InputError(directory_.string(), "exists and is not a folder");
  }
  io::requireCreatable(directory_);
  for (const char* sub : {"color", "depth", "labels"}) {
    std::filesystem::create_directories(directory_ / sub, ec);
    if (ec) {
      throw core::InputError((directory_ / sub).string(), "cannot create folder: " + ec.message());
    }
  }
}

void SessionWriter::add(const Frame& frame) {
  if (!frames_.empty() && (frame.info.index <= frames_.back().index || frame.info.stamp < frames_.back().stamp)) {
    throw core::InputError(directory_.string(),
                           "frame " + std::to_string(frame.info.index) + ": index and stamp must increase");
  }
  const auto checkSize = [&](const auto& image, const char* what) {
    if (image.width != camera_.width || image.height != camera_.height) {
      throw core::InputError(directory_.string(), std::string("frame ") + std::to_string(frame.info.index) + ": " +
                                                      what + " is " + std::to_string(image.width) + " x " +
                                                      std::to_string(image.height) + ", the camera is " +
                                                      std::to_string(camera_.width) + " x " +
                                                      std::to_string(camera_.height));
    }
  };
  checkSize(frame.color, "colour");
  checkSize(frame.depth, "depth");
  FrameInfo info = frame.info;
  const std::string name = frameName(info.index);
  info.color = "color/" + name;
  info.depth = "depth/" + name;
  io::writeColorPng(directory_ / info.color, frame.color);
  io::writeU16Png(directory_ / info.depth, frame.depth);
  if (frame.labels) {
    checkSize(*frame.labels, "labels");
    info.labels = "labels/" + name;
    io::writeU16Png(directory_ / info.labels, *frame.labels);
  } else {
    info.labels.clear();
  }
  frames_.push_back(info);
  poses_.push_back(frame.reportedPose);
}

void SessionWriter::finish(const nlohmann::json& extra) {
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameInfo& f : frames_) {
    nlohmann::json j = {{"index", f.index}, {"stamp", f.stamp}, {"color", f.color}, {"depth", f.depth}};
    if (!f.labels.empty()) {
      j["labels"] = f.labels;
    }
    if (f.joints) {
      j["joints"] = *f.joints;
    }
    frames.push_back(j);
  }
  nlohmann::json root = {
      {"format", kFormat}, {"version", kVersion}, {"camera", intrinsicsToJson(camera_)}, {"frames", frames}};
  for (const auto& [key, value] : extra.items()) {
    if (!root.contains(key)) {
      root[key] = value;
    }
  }
  io::writeTextFile(directory_ / "session.json", root.dump(2) + "\n");
  std::string poses =
      "# pomeseg session: camera optical frame in base as reported by the arm (TUM: stamp tx ty tz qx qy qz qw)\n";
  bool any = false;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (poses_[i]) {
      poses += tumLine(frames_[i].stamp, *poses_[i]);
      any = true;
    }
  }
  if (any) {
    io::writeTextFile(directory_ / "poses.txt", poses);
  }
}

void writeSceneGroundTruth(const std::filesystem::path& directory, const SceneGroundTruth& truth) {
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& a : truth.apples) {
    apples.push_back({{"id", a.id},
                      {"center", {a.centre.x(), a.centre.y(), a.centre.z()}},
                      {"radius", a.radius},
                      {"visible_fraction", a.visibleFraction},
                      {"cluster", a.cluster}});
  }
  nlohmann::json instances = nlohmann::json::array();
  for (const auto& i : truth.instances) {
    instances.push_back({{"id", i.id}, {"class", i.cls}});
  }
  nlohmann::json poses = nlohmann::json::array();
  for (std::size_t k = 0; k < truth.truePoses.size(); ++k) {
    poses.push_back({{"index", k}, {"pose", core::toTum(truth.truePoses[k])}});
  }
  nlohmann::json root = {{"format", "pomeseg-scene-gt"},
                         {"version", 1},
                         {"frame", "base"},
                         {"units", "m"},
                         {"apples", apples},
                         {"instances", instances},
                         {"camera_poses_true", poses}};
  for (const auto& [key, value] : truth.metadata.items()) {
    if (!root.contains(key)) {
      root[key] = value;
    }
  }
  io::writeTextFile(directory / "scene_gt.json", root.dump(2) + "\n");
}

}  // namespace pomeseg::session
