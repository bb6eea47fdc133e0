#include "engine/session/session.h"

#include "engine/core/camera_profile.h"
#include "engine/core/error.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::session {

std::string SceneGroundTruth::classOf(int id) const {
  if (id == 0) {
    return "none";
  }
  const auto it =
      std::find_if(instances.begin(), instances.end(), [&](const InstanceGroundTruth& i) { return i.id == id; });
  return it == instances.end() ? std::string() : it->cls;
}

nlohmann::json intrinsicsToJson(const core::CameraIntrinsics& k) {
  nlohmann::json j = {{"width", k.width}, {"height", k.height},         {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx},
                      {"cy", k.cy},       {"depth_scale", k.depthScale}};
  if (!k.distortionModel.empty()) {
    j["distortion"] = {{"model", k.distortionModel}, {"coeffs", k.distortionCoeffs}};
  }
  if (!k.cameraProfile.empty()) {
    j["camera_profile"] = k.cameraProfile;
  }
  return j;
}

core::CameraIntrinsics intrinsicsFromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) {
    throw core::InputError(source, "intrinsics must be an object {width, height, fx, fy, cx, cy, depth_scale}");
  }
  core::CameraIntrinsics k;
  const auto number = [&](const char* key) {
    const auto it = j.find(key);
    if (it == j.end()) {
      throw core::InputError(source, std::string("intrinsics field '") + key + "' is missing");
    }
    if (!it->is_number() || !std::isfinite(it->get<double>())) {
      throw core::InputError(source,
                             std::string("intrinsics field '") + key + "' must be a finite number, got " + it->dump());
    }
    return it->get<double>();
  };
  const auto integer = [&](const char* key) {
    const double v = number(key);
    if (v != std::floor(v) || v < 1 || v > 16384) {
      throw core::InputError(
          source, std::string("intrinsics field '") + key + "' must be an integer 1..16384, got " + std::to_string(v));
    }
    return static_cast<int>(v);
  };
  k.width = integer("width");
  k.height = integer("height");
  k.fx = number("fx");
  k.fy = number("fy");
  k.cx = number("cx");
  k.cy = number("cy");
  k.depthScale = number("depth_scale");
  if (const auto d = j.find("distortion"); d != j.end() && !d->is_null()) {
    if (!d->is_object() || !d->contains("model") || !(*d)["model"].is_string()) {
      throw core::InputError(source, "intrinsics field 'distortion' must be {\"model\": name, \"coeffs\": [...]}");
    }
    k.distortionModel = (*d)["model"].get<std::string>();
    if (d->contains("coeffs")) {
      if (!(*d)["coeffs"].is_array()) {
        throw core::InputError(source, "intrinsics field 'distortion.coeffs' must be an array of numbers");
      }
      for (const auto& c : (*d)["coeffs"]) {
        if (!c.is_number()) {
          throw core::InputError(source, "intrinsics field 'distortion.coeffs' must be an array of numbers");
        }
        k.distortionCoeffs.push_back(c.get<double>());
      }
    }
  }
  if (const auto p = j.find("camera_profile"); p != j.end() && !p->is_null()) {
    if (!p->is_string()) {
      throw core::InputError(source, "intrinsics field 'camera_profile' must be a camera profile's name");
    }
    k.cameraProfile = core::cameraProfile(p->get<std::string>(), source).name;  // unknown names are refused
  }
  if (const auto problem = k.problem()) {
    throw core::InputError(source, "bad intrinsics: " + *problem);
  }
  return k;
}

}  // namespace pomeseg::session
