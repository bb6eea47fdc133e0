#include "engine/robot/mount_file.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <cmath>

namespace pomeseg::robot {
namespace {

using nlohmann::json;

constexpr double kLargestOffset = 0.5;  ///< m from the flange: beyond it a mount is a typo, not a bracket

std::array<double, 4> numbers(const json& doc, const std::string& key, std::size_t count, const std::string& source) {
  const auto it = doc.find(key);
  if (it == doc.end()) {
    throw core::InputError(source, "field '" + key + "' is missing");
  }
  if (!it->is_array() || it->size() != count) {
    throw core::InputError(source, "field '" + key + "' must be an array of " + std::to_string(count) + " numbers");
  }
  std::array<double, 4> out{};
  for (std::size_t i = 0; i < count; ++i) {
    if (!(*it)[i].is_number() || !std::isfinite((*it)[i].get<double>())) {
      throw core::InputError(source, "field '" + key + "' must hold finite numbers");
    }
    out[i] = (*it)[i].get<double>();
  }
  return out;
}

}  // namespace

json mountToJson(const MountRecord& record) {
  const Eigen::Vector3d t = record.mount.handToCamera.translation();
  Eigen::Quaterniond q(record.mount.handToCamera.linear());
  if (q.w() < 0.0) {
    q.coeffs() = -q.coeffs();
  }
  return {{"format", kMountFormat},
          {"version", kMountVersion},
          {"parent", "right_hand"},
          {"child", "camera_optical"},
          {"translation_m", {t.x(), t.y(), t.z()}},
          {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"source", record.source},
          {"calibration", record.calibration}};
}

MountRecord mountFromJson(const json& doc, const std::string& source) {
  if (!doc.is_object()) {
    throw core::InputError(source, "a mount file must be a JSON object");
  }
  if (!doc.contains("format") || doc["format"] != kMountFormat) {
    throw core::InputError(source, std::string("not a mount file (\"format\" must be \"") + kMountFormat + "\")");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer()) {
    throw core::InputError(source, "field 'version' must be an integer");
  }
  if (doc["version"].get<long long>() > kMountVersion) {
    throw core::InputError(source, "version " + doc["version"].dump() + " is newer than this build reads (" +
                                       std::to_string(kMountVersion) + ")");
  }
  for (const char* frame : {"parent", "child"}) {
    if (doc.contains(frame) && !doc[frame].is_string()) {
      throw core::InputError(source, std::string("field '") + frame + "' must be a string");
    }
  }
  if (doc.contains("parent") && doc["parent"] != "right_hand") {
    throw core::InputError(source,
                           "field 'parent' must be \"right_hand\" (the flange frame the mount is given in), "
                           "got " +
                               doc["parent"].dump());
  }
  const auto t = numbers(doc, "translation_m", 3, source);
  const auto q = numbers(doc, "rotation_xyzw", 4, source);
  const Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
  if (std::abs(quaternion.norm() - 1.0) > 1e-3) {
    throw core::InputError(
        source, "field 'rotation_xyzw' must be a unit quaternion (norm " + std::to_string(quaternion.norm()) + ")");
  }
  const Eigen::Vector3d translation(t[0], t[1], t[2]);
  if (translation.norm() > kLargestOffset) {
    throw core::InputError(source, "field 'translation_m' puts the camera " + std::to_string(translation.norm()) +
                                       " m from the flange (at most 0.5 m; the mount is in metres)");
  }
  MountRecord record;
  record.mount.handToCamera = Eigen::Isometry3d::Identity();
  record.mount.handToCamera.linear() = quaternion.normalized().toRotationMatrix();
  record.mount.handToCamera.translation() = translation;
  if (doc.contains("source")) {
    if (!doc["source"].is_string()) {
      throw core::InputError(source, "field 'source' must be a string");
    }
    record.source = doc["source"].get<std::string>();
  }
  record.calibration = doc.value("calibration", json(nullptr));
  return record;
}

MountRecord readMountFile(const std::filesystem::path& path) {
  return mountFromJson(io::readJsonFile(path, 1U << 20U), path.string());
}

void writeMountFile(const std::filesystem::path& path, const MountRecord& record) {
  io::writeJsonFile(path, mountToJson(record));
}

}  // namespace pomeseg::robot
