#include "engine/scan/run_config.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace pomeseg::scan {

nlohmann::json runConfigToJson(const RunConfig& config) {
  nlohmann::json all = perception::pipelineConfigToJson(config.pipeline);
  all["segmentation"] = segmentation::segmentationConfigToJson(config.segmentation);
  return all;
}

RunConfig runConfigFromJson(const nlohmann::json& document, const std::string& origin) {
  if (!document.is_object()) {
    throw core::InputError(origin, "a configuration must be a JSON object");
  }
  nlohmann::json rest = document;
  RunConfig config;
  if (const auto it = rest.find("segmentation"); it != rest.end()) {
    config.segmentation = segmentation::segmentationConfigFromJson(*it, origin);
    rest.erase("segmentation");
  }
  config.pipeline = perception::pipelineConfigFromJson(rest, origin);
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
