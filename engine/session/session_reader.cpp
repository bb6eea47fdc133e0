#include "engine/session/session_reader.h"

#include "engine/core/error.h"
#include "engine/io/folder_confinement.h"
#include "engine/io/image_io.h"
#include "engine/io/json_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace pomeseg::session {
namespace {

constexpr std::uintmax_t kMaxJsonBytes = 64U << 20U;

nlohmann::json readJson(const std::filesystem::path& path) {
  return io::readJsonFile(path, kMaxJsonBytes);
}

/// A relative path inside the session (no absolute paths, no "..").
std::string relativeFile(const nlohmann::json& j, const char* key, const std::string& where,
                         const std::filesystem::path& source, bool required) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    if (required) {
      throw core::InputError(source.string(), where + "." + key + " is missing");
    }
    return {};
  }
  if (!it->is_string() || it->get<std::string>().empty()) {
    throw core::InputError(source.string(), where + "." + key + " must be a file name");
  }
  const std::filesystem::path p = it->get<std::string>();
  for (const auto& part : p) {
    if (part == "..") {
      throw core::InputError(source.string(), where + "." + key + " '" + p.string() + "' leaves the session folder");
    }
  }
  if (p.is_absolute()) {
    throw core::InputError(source.string(),
                           where + "." + key + " '" + p.string() + "' must be relative to the session folder");
  }
  return p.string();
}

}  // namespace

SessionReader::SessionReader(std::filesystem::path directory) : directory_(std::move(directory)) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory_, ec)) {
    throw core::InputError(directory_.string(),
                           std::filesystem::exists(directory_, ec) ? "is not a folder" : "no such folder");
  }
  readManifest();
  readPoses();
  readGroundTruth();
}

void SessionReader::readManifest() {
  const auto path = directory_ / "session.json";
  manifest_ = readJson(path);
  const std::string source = path.string();
  if (!manifest_.is_object()) {
    throw core::InputError(source, "must be a JSON object");
  }
  if (!manifest_.contains("format") || !manifest_["format"].is_string() || manifest_["format"] != kFormat) {
    throw core::InputError(source, "field 'format' must be \"pomeseg-session\"");
  }
  if (!manifest_.contains("version") || !manifest_["version"].is_number_integer() ||
      manifest_["version"].get<std::int64_t>() != kVersion) {
    throw core::InputError(source, "field 'version' must be 1 (this build reads version 1 sessions)");
  }
  if (!manifest_.contains("camera")) {
    throw core::InputError(source, "field 'camera' (the intrinsics) is missing");
  }
  camera_ = intrinsicsFromJson(manifest_["camera"], source);
  const auto frames = manifest_.find("frames");
  if (frames == manifest_.end() || !frames->is_array()) {
    throw core::InputError(source, "field 'frames' must be an array");
  }
  if (frames->empty()) {
    throw core::InputError(source, "the session has no frames");
  }
  for (std::size_t i = 0; i < frames->size(); ++i) {
    const auto& f = (*frames)[i];
    const std::string where = "frames[" + std::to_string(i) + "]";
    if (!f.is_object()) {
      throw core::InputError(source, where + " must be an object");
    }
    FrameInfo info;
    if (!f.contains("index") || !f["index"].is_number_integer() || f["index"].get<long long>() < 0) {
      throw core::InputError(source, where + ".index must be a non-negative integer");
    }
    info.index =
        static_cast<int>(io::integerIn(f["index"], 0, std::numeric_limits<int>::max(), source, where + ".index"));
    if (!f.contains("stamp") || !f["stamp"].is_number() || !std::isfinite(f["stamp"].get<double>())) {
      throw core::InputError(source, where + ".stamp must be a finite number of seconds");
    }
    info.stamp = f["stamp"].get<double>();
    if (!frames_.empty() && (info.index <= frames_.back().index || info.stamp < frames_.back().stamp)) {
      throw core::InputError(source, where + ": index and stamp must increase from frame to frame");
    }
    info.color = relativeFile(f, "color", where, path, true);
    info.depth = relativeFile(f, "depth", where, path, true);
    info.labels = relativeFile(f, "labels", where, path, false);
    for (const std::string* file : {&info.color, &info.depth, &info.labels}) {
      if (file->empty()) {
        continue;
      }
      if (!std::filesystem::exists(directory_ / *file)) {
        throw core::InputError((directory_ / *file).string(), "missing (listed in session.json " + where + ")");
      }
      // A session may come from someone else: a link inside it must not lead out of its folder.
      if (!io::resolvedInside(directory_, directory_ / *file)) {
        throw core::InputError((directory_ / *file).string(),
                               "leads out of the session folder (a link; listed in session.json " + where + ")");
      }
    }
    if (const auto joints = f.find("joints"); joints != f.end() && !joints->is_null()) {
      if (!joints->is_array() || joints->size() != 7) {
        throw core::InputError(source, where + ".joints must be 7 joint angles (rad)");
      }
      std::array<double, 7> q{};
      for (std::size_t k = 0; k < 7; ++k) {
        if (!(*joints)[k].is_number() || !std::isfinite((*joints)[k].get<double>())) {
          throw core::InputError(source, where + ".joints[" + std::to_string(k) + "] must be a finite number");
        }
        q[k] = (*joints)[k].get<double>();
      }
      info.joints = q;
    }
    frames_.push_back(info);
  }
}

void SessionReader::readPoses() {
  const auto path = directory_ / "poses.txt";
  if (!std::filesystem::exists(path)) {
    return;  // a session without an arm: single-view frames
  }
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream words(line);
    double stamp = 0.0;
    std::array<double, 7> values{};
    bool ok = static_cast<bool>(words >> stamp);
    for (double& v : values) {
      ok = ok && static_cast<bool>(words >> v);
    }
    std::string rest;
    if (!ok || (words >> rest)) {
      throw core::InputError(path.string(),
                             "line " + std::to_string(number) + ": expected 8 numbers (stamp tx ty tz qx qy qz qw)");
    }
    const auto pose = core::fromTum(values);
    if (!pose) {
      throw core::InputError(path.string(),
                             "line " + std::to_string(number) +
                                 ": not a valid pose (non-finite value, or the quaternion is not unit length)");
    }
    const std::size_t k = poses_.size();
    if (k >= frames_.size()) {
      throw core::InputError(path.string(),
                             "more poses than the " + std::to_string(frames_.size()) + " frames of session.json");
    }
    if (std::abs(stamp - frames_[k].stamp) > 1e-3) {
      throw core::InputError(path.string(), "line " + std::to_string(number) + ": stamp " + std::to_string(stamp) +
                                                " does not match frame " + std::to_string(frames_[k].index) +
                                                " (stamp " + std::to_string(frames_[k].stamp) + ")");
    }
    poses_.push_back(*pose);
  }
  if (poses_.size() != frames_.size()) {
    throw core::InputError(path.string(),
                           std::to_string(poses_.size()) + " poses for " + std::to_string(frames_.size()) + " frames");
  }
}

void SessionReader::readGroundTruth() {
  const auto path = directory_ / "scene_gt.json";
  if (!std::filesystem::exists(path)) {
    return;
  }
  const nlohmann::json j = readJson(path);
  const std::string source = path.string();
  if (!j.is_object() || !j.contains("apples") || !j["apples"].is_array()) {
    throw core::InputError(source, "field 'apples' must be an array");
  }
  SceneGroundTruth truth;
  for (std::size_t i = 0; i < j["apples"].size(); ++i) {
    const auto& a = j["apples"][i];
    const std::string where = "apples[" + std::to_string(i) + "]";
    if (!a.is_object() || !a.contains("id") || !a["id"].is_number_integer() || !a.contains("center") ||
        !a["center"].is_array() || a["center"].size() != 3 || !a.contains("radius") || !a["radius"].is_number()) {
      throw core::InputError(source, where + " needs id, center [x, y, z] and radius");
    }
    AppleGroundTruth apple;
    apple.id = static_cast<int>(io::integerIn(a["id"], std::numeric_limits<int>::min(), std::numeric_limits<int>::max(),
                                              source, where + ".id"));
    for (int k = 0; k < 3; ++k) {
      if (!a["center"][k].is_number()) {
        throw core::InputError(source, where + ".center must hold numbers");
      }
      apple.centre[k] = a["center"][k].get<double>();
    }
    apple.radius = a["radius"].get<double>();
    apple.visibleFraction = a.value("visible_fraction", 1.0);
    apple.cluster = a.value("cluster", -1);
    if (!apple.centre.allFinite() || !(apple.radius > 0.0) ||
        !(apple.visibleFraction >= 0.0 && apple.visibleFraction <= 1.0)) {
      throw core::InputError(source,
                             where + ": centre must be finite, radius positive, visible_fraction within [0, 1]");
    }
    truth.apples.push_back(apple);
  }
  if (const auto it = j.find("instances"); it != j.end() && it->is_array()) {
    for (const auto& inst : *it) {
      if (inst.is_object() && inst.contains("id") && inst["id"].is_number_integer() && inst.contains("class") &&
          inst["class"].is_string()) {
        truth.instances.push_back(
            {static_cast<int>(io::integerIn(inst["id"], std::numeric_limits<int>::min(),
                                            std::numeric_limits<int>::max(), source, "instances id")),
             inst["class"].get<std::string>()});
      }
    }
  }
  if (const auto it = j.find("camera_poses_true"); it != j.end() && it->is_array()) {
    for (const auto& p : *it) {
      if (!p.is_object() || !p.contains("pose") || !p["pose"].is_array() || p["pose"].size() != 7) {
        throw core::InputError(source, "camera_poses_true entries need \"pose\": [tx, ty, tz, qx, qy, qz, qw]");
      }
      std::array<double, 7> v{};
      for (std::size_t k = 0; k < 7; ++k) {
        v[k] = p["pose"][k].is_number() ? p["pose"][k].get<double>() : NAN;
      }
      const auto pose = core::fromTum(v);
      if (!pose) {
        throw core::InputError(source, "camera_poses_true holds an invalid pose");
      }
      truth.truePoses.push_back(*pose);
    }
  }
  for (const char* key : {"scene", "seed", "noise", "fk_error", "sensor", "calibration", "light"}) {
    if (j.contains(key)) {
      truth.metadata[key] = j[key];
    }
  }
  truth_ = std::move(truth);
}

Frame SessionReader::readFrame(std::size_t i) const {
  if (i >= frames_.size()) {
    throw core::InputError(directory_.string(), "frame " + std::to_string(i) + " does not exist (the session has " +
                                                    std::to_string(frames_.size()) + ")");
  }
  Frame frame;
  frame.info = frames_[i];
  const auto checkSize = [&](std::int64_t width, std::int64_t height, const std::string& file) {
    if (width != camera_.width || height != camera_.height) {
      throw core::InputError((directory_ / file).string(), std::to_string(width) + " x " + std::to_string(height) +
                                                               " pixels, session.json's camera is " +
                                                               std::to_string(camera_.width) + " x " +
                                                               std::to_string(camera_.height));
    }
  };
  // A PNG's declared size is checked before it is decoded: a hostile header allocates nothing.
  const auto checkDeclaredSize = [&](const std::string& file) {
    std::optional<io::PngHeader> header;
    try {
      header = io::readPngHeader(directory_ / file);
    } catch (const core::InputError&) {
      return;  // the reader names what is wrong with it
    }
    if (header) {
      checkSize(header->width, header->height, file);
    }
  };
  checkDeclaredSize(frame.info.color);
  frame.color = io::readColorImage(directory_ / frame.info.color);
  checkSize(frame.color.width, frame.color.height, frame.info.color);
  checkDeclaredSize(frame.info.depth);
  frame.depth = io::readU16Image(directory_ / frame.info.depth);
  checkSize(frame.depth.width, frame.depth.height, frame.info.depth);
  if (!frame.info.labels.empty()) {
    checkDeclaredSize(frame.info.labels);
    frame.labels = io::readU16Image(directory_ / frame.info.labels);
    checkSize(frame.labels->width, frame.labels->height, frame.info.labels);
  }
  if (!poses_.empty()) {
    frame.reportedPose = poses_[i];
  }
  return frame;
}

}  // namespace pomeseg::session
