/// @brief RunConfig: every perception and segmentation parameter of a run as one JSON document, and the one rule for
/// overriding the sampler from a command line or the Scan dock.
#pragma once

#include "engine/perception/pipeline_config.h"
#include "engine/segmentation/segmentation.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace pomeseg::scan {

/// The document `pomeseg-cli config` prints, `--config FILE` reads and the GUI's Pipeline settings edit: the
/// perception sections at the top level plus a "segmentation" object.
/// Which camera a run's defaults were derived for (the document's "camera" object). Threading: a plain value.
struct CameraChoice {
  std::string profile;           ///< a core::cameraProfiles() name; "" keeps the SR300 defaults
  double workingDistance = 0.0;  ///< m to the canopy; 0: the profile's typical range
};

/// The document's "camera" object, when present, decides the defaults (scan::cameraDefaults); every other value in
/// the document overrides them.
struct RunConfig {
  CameraChoice camera;
  perception::PipelineConfig pipeline = perception::defaultPipelineConfig();
  segmentation::SegmentationConfig segmentation;
};

/// The defaults, or any config, as the JSON document.
[[nodiscard]] nlohmann::json runConfigToJson(const RunConfig& config);
[[nodiscard]] nlohmann::json runConfigToJson();
/// Parses the document; an unknown key or a bad value throws core::InputError naming `origin` and the field.
[[nodiscard]] RunConfig runConfigFromJson(const nlohmann::json& document, const std::string& origin);
/// Parses JSON text (a syntax error is a core::InputError naming `origin` too).
[[nodiscard]] RunConfig runConfigFromText(const std::string& text, const std::string& origin);
/// Reads a --config file (core::InputError: missing, unreadable, malformed).
[[nodiscard]] RunConfig readRunConfig(const std::filesystem::path& path);

/// What a command line or the Scan dock sets on top of the document; unset fields keep the document's values.
struct SamplerOverrides {
  std::optional<std::string> method;  ///< "dp-gpis" or "baseline"
  std::optional<int> sweeps;          ///< burn-in becomes min(the document's burn-in, sweeps / 3)
  std::optional<int> chains;
  std::optional<double> concentration;  ///< α
  std::optional<int> minPartsPerObject;
  std::optional<std::uint64_t> seed;
};

/// Applies the overrides (the only place the rule lives). Throws core::InputError for values out of range.
void applyOverrides(RunConfig& config, const SamplerOverrides& overrides);

}  // namespace pomeseg::scan
