#include "widgets/scan/scan_settings.h"

#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

namespace pomeseg::widgets {

const char* cameraChoiceName(CameraChoice camera) {
  return camera == CameraChoice::Ros ? "ros" : "sim";
}

std::optional<CameraChoice> cameraChoiceFromName(const QString& name) {
  if (name == QLatin1String("sim")) {
    return CameraChoice::Simulated;
  }
  if (name == QLatin1String("ros")) {
    return CameraChoice::Ros;
  }
  return std::nullopt;
}

scan::RunConfig runConfigOf(const ScanSettings& settings) {
  nlohmann::json document = settings.pipelineJson.isEmpty()
                                ? nlohmann::json::object()
                                : io::parseJson(settings.pipelineJson.toStdString(), "pipeline settings");
  if (!settings.cameraProfile.isEmpty() && document.is_object() && !document.contains("camera")) {
    document["camera"] = {{"profile", settings.cameraProfile.toStdString()}, {"working_distance", 0.0}};
  }
  scan::RunConfig config = scan::runConfigFromJson(document, "pipeline settings");
  scan::SamplerOverrides overrides;
  overrides.sweeps = settings.sweeps;
  overrides.chains = settings.chains;
  overrides.concentration = settings.alpha;
  overrides.minPartsPerObject = settings.minPartsPerObject;
  overrides.seed = settings.seed;
  scan::applyOverrides(config, overrides);
  return config;
}

}  // namespace pomeseg::widgets
