#include "widgets/scan/scan_settings.h"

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
  scan::RunConfig config = settings.pipelineJson.isEmpty()
                               ? scan::RunConfig{}
                               : scan::runConfigFromText(settings.pipelineJson.toStdString(), "pipeline settings");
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
