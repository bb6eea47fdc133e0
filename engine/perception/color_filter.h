/// @brief The paper's colour filter: keep points whose HSV colour is near a model colour (hue wraps around).
#pragma once

#include "engine/core/point_cloud.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace pomeseg::perception {

/// H, S, V in [0, 1] (hue as a fraction of the circle).
[[nodiscard]] Eigen::Vector3f rgbToHsv(const core::Rgb8& rgb);

/// Weighted Euclidean distance in HSV; the hue difference is taken around the circle (≤ 0.5).
[[nodiscard]] float hsvDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& weights);

struct ColorFilterOptions {
  bool enabled = true;
  /// Model colours (HSV); a point is kept when it is within `threshold` of any of them.
  std::vector<Eigen::Vector3f> models;
  float threshold = 0.2F;
  Eigen::Vector3f weights{1.F, 0.5F, 0.5F};  ///< H, S, V: hue matters most; shading changes V
};

/// Presets: "red" (red apples), "green" (green / yellow-green apples, not leaf green),
/// "bicolour" (red and yellow), "apples" (all of them). nullopt for unknown names.
[[nodiscard]] std::optional<ColorFilterOptions> colorFilterPreset(const std::string& name);
[[nodiscard]] const std::vector<std::string>& colorFilterPresetNames();

/// Indices of the points kept. A cloud without colour keeps every point (the filter cannot judge).
[[nodiscard]] std::vector<std::size_t> colorFilterIndices(const core::PointCloud& cloud, const ColorFilterOptions& options);

/// The points at `indices`, every channel and field carried along.
[[nodiscard]] core::PointCloud selectPoints(const core::PointCloud& cloud, const std::vector<std::size_t>& indices);

}  // namespace pomeseg::perception
