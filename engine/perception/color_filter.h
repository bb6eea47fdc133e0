/// @brief The paper's colour filter: keep points whose HSV colour is near a model colour (hue wraps around).
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/perception/learned_color_model.h"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::perception {

/// H, S, V in [0, 1] (hue as a fraction of the circle).
[[nodiscard]] Eigen::Vector3f rgbToHsv(const core::Rgb8& rgb);

/// Weighted Euclidean distance in HSV; the hue difference is taken around the circle (≤ 0.5).
[[nodiscard]] float hsvDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& weights);

/// A model colour and how far (weighted HSV distance) a point may be from it.
struct ColorModel {
  Eigen::Vector3f hsv = Eigen::Vector3f::Zero();
  float tolerance = 0.05F;
};

struct ColorFilterOptions {
  bool enabled = true;
  /// A point is kept when it is within tolerance × toleranceScale of any model.
  std::vector<ColorModel> models;
  float toleranceScale = 1.F;  ///< the user's threshold knob: > 1 keeps more, < 1 fewer
  /// H, S, V weights of the distance. Hue separates fruit from leaves; brightness changes with
  /// light and shading (the real apple of tests/data has V ≈ 0.2, simulated ones 0.5–0.8),
  /// so it barely counts.
  Eigen::Vector3f weights{1.F, 0.05F, 0.01F};
  float minSaturation = 0.15F;  ///< greys (wires, posts, specular spots) never pass
  /// A colour model learned from labels (`color_filter.model`): when set it decides alone, and the HSV models,
  /// weights and minimum saturation above are not used.
  std::shared_ptr<const LearnedColorModel> learned;
  std::string learnedPath;  ///< the file `learned` was read from, as the config names it ("" when none)
};

/// Presets, calibrated on the real apple of tests/data and on simulated apples, leaves and
/// branches (docs/perception.md): "red" (red apples), "green" (yellow-green apples, short of leaf
/// green), "bicolour" (red and yellow), "apples" (all three). nullopt for unknown names.
[[nodiscard]] std::optional<ColorFilterOptions> colorFilterPreset(const std::string& name);
[[nodiscard]] const std::vector<std::string>& colorFilterPresetNames();

/// Indices of the points kept. A cloud without colour keeps every point (the filter cannot judge).
[[nodiscard]] std::vector<std::size_t> colorFilterIndices(const core::PointCloud& cloud,
                                                          const ColorFilterOptions& options);

/// Whether the filter keeps one colour; a disabled or empty filter keeps everything.
[[nodiscard]] bool colorFilterKeeps(const core::Rgb8& color, const ColorFilterOptions& options);
/// The HSV models alone (H, S, V in [0, 1]), without a learned model.
[[nodiscard]] bool hsvModelsKeep(const Eigen::Vector3f& hsv, const ColorFilterOptions& options);

/// The points at `indices`, every channel and field carried along.
[[nodiscard]] core::PointCloud selectPoints(const core::PointCloud& cloud, const std::vector<std::size_t>& indices);

}  // namespace pomeseg::perception
