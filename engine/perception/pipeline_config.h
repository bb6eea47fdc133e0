/// @brief PipelineConfig: every parameter of the perception pipeline, read from and written to JSON.
#pragma once

#include "engine/perception/color_filter.h"
#include "engine/perception/depth_smoothing.h"
#include "engine/perception/outlier_filter.h"
#include "engine/perception/registration.h"
#include "engine/perception/supervoxels.h"

#include <nlohmann/json.hpp>

#include <string>

namespace pomeseg::perception {

struct PipelineConfig {
  // Per view.
  bool rangeEnabled = true;
  double rangeMin = 0.2;                 ///< m along the optical axis (the SR300's near limit)
  double rangeMax = 1.0;                 ///< m; farther points are noisy (σ ≈ 6 mm at 1 m)
  double viewVoxel = 0.003;              ///< m: each view is down-sampled to this before filtering
  DepthSmoothingOptions depthSmoothing;  ///< off by default (the SR300 at 0.3–0.5 m does not need it)
  OutlierOptions outliers;
  RegistrationOptions registration;
  bool anchorToArm = true;  ///< after registration, move the whole map to agree best with every arm pose
  // Map.
  double mapVoxel = 0.003;             ///< m
  std::string colorPreset = "apples";  ///< red, green, bicolour, apples; "" keeps the options below
  ColorFilterOptions color;
  SupervoxelOptions supervoxels;
  bool supervoxelsEnabled = true;
};

/// Defaults (colour filter from its preset).
[[nodiscard]] PipelineConfig defaultPipelineConfig();

/// Reads a config object; missing fields keep their defaults, unknown ones are an error.
/// Throws core::InputError naming `source` and the field.
/// `base` supplies the values the document leaves out (the defaults, or a camera profile's).
[[nodiscard]] PipelineConfig pipelineConfigFromJson(const nlohmann::json& json, const std::string& source,
                                                    const PipelineConfig& base = defaultPipelineConfig());
[[nodiscard]] PipelineConfig readPipelineConfig(const std::string& path);
[[nodiscard]] nlohmann::json pipelineConfigToJson(const PipelineConfig& config);

}  // namespace pomeseg::perception
