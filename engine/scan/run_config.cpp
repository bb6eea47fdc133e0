#include "engine/scan/run_config.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/scan/camera_defaults.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pomeseg::scan {

nlohmann::json runConfigToJson(const RunConfig& config) {
  nlohmann::json all = perception::pipelineConfigToJson(config.pipeline);
  all["segmentation"] = segmentation::segmentationConfigToJson(config.segmentation);
  if (!config.camera.profile.empty()) {
    all["camera"] = {{"profile", config.camera.profile}, {"working_distance", config.camera.workingDistance}};
  }
  return all;
}

nlohmann::json runConfigToJson() {
  static const RunConfig defaults;
  return runConfigToJson(defaults);
}

RunConfig runConfigFromJson(const nlohmann::json& document, const std::string& origin) {
  if (!document.is_object()) {
    throw core::InputError(origin, "a configuration must be a JSON object");
  }
  nlohmann::json rest = document;
  CameraChoice camera;
  if (const auto it = rest.find("camera"); it != rest.end()) {
    const auto bad = [&](const std::string& why) { throw core::InputError(origin, "field 'camera' " + why); };
    if (!it->is_object()) {
      bad("must be an object {\"profile\": NAME, \"working_distance\": metres}");
    }
    for (const auto& [key, value] : it->items()) {
      if (key == "profile") {
        if (!value.is_string()) {
          bad("'profile' must be a camera profile's name");
        }
        camera.profile = value.get<std::string>();
      } else if (key == "working_distance") {
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0) {
          bad("'working_distance' must be metres (0: the profile's typical range)");
        }
        camera.workingDistance = value.get<double>();
      } else {
        bad("has an unknown key '" + key + "'");
      }
    }
    rest.erase("camera");
  }
  RunConfig config = cameraDefaults(camera, origin);
  config.camera = camera;
  if (const auto it = rest.find("segmentation"); it != rest.end()) {
    config.segmentation = segmentation::segmentationConfigFromJson(*it, origin, config.segmentation);
    rest.erase("segmentation");
  }
  config.pipeline = perception::pipelineConfigFromJson(rest, origin, config.pipeline);
  return config;
}

RunConfig runConfigFromText(const std::string& text, const std::string& origin) {
  return runConfigFromJson(io::parseJson(text, origin), origin);
}

RunConfig readRunConfig(const std::filesystem::path& path) {
  return runConfigFromJson(io::readJsonFile(path), path.string());
}

void applyOverrides(RunConfig& config, const SamplerOverrides& overrides) {
  segmentation::SegmentationConfig& s = config.segmentation;
  if (overrides.method) {
    if (*overrides.method != "dp-gpis" && *overrides.method != "baseline") {
      throw core::InputError("method", "'" + *overrides.method + "' is not a method (dp-gpis, baseline)");
    }
    s.method = *overrides.method;
  }
  if (overrides.sweeps) {
    if (*overrides.sweeps < 1) {
      throw core::InputError("sweeps", "must be at least 1");
    }
    s.sampler.sweeps = *overrides.sweeps;
    s.sampler.burnIn = std::min(s.sampler.burnIn, *overrides.sweeps / 3);
  }
  if (overrides.chains) {
    if (*overrides.chains < 1) {
      throw core::InputError("chains", "must be at least 1");
    }
    s.sampler.chains = *overrides.chains;
  }
  if (overrides.concentration) {
    if (!(*overrides.concentration > 0.0)) {
      throw core::InputError("alpha", "must be a positive number");
    }
    s.sampler.concentration = *overrides.concentration;
  }
  if (overrides.minPartsPerObject) {
    if (*overrides.minPartsPerObject < 1) {
      throw core::InputError("minimum parts per apple", "must be at least 1");
    }
    s.minPartsPerObject = *overrides.minPartsPerObject;
  }
  if (overrides.seed) {
    s.sampler.seed = *overrides.seed;
  }
}

}  // namespace pomeseg::scan
