/// @brief Procedural albedo of scene surfaces: textured apples (red, bicolour, green), leaves, bark, metal.
#pragma once

#include "engine/sim/scene.h"

#include <Eigen/Core>

namespace pomeseg::sim {

/// Linear albedo (0..1 per channel) at surface point `p` (base frame) with outward normal `n`.
/// `local` is the point in the shape's own frame (used so textures move with the object).
[[nodiscard]] Eigen::Vector3f albedo(const Material& material, const Eigen::Vector3f& p, const Eigen::Vector3f& local,
                                     const Eigen::Vector3f& n);

/// The linear albedo of an sRGB colour given as hue (degrees), saturation and value (0..1): scene colours are drawn
/// in HSV, the space the colour filter and the real-image statistics use (docs/simulator.md, "Colours").
[[nodiscard]] Eigen::Vector3f albedoFromHsv(float hueDegrees, float saturation, float value);

/// Rec. 709 luminance of a linear colour.
[[nodiscard]] inline float luminance(const Eigen::Vector3f& c) {
  return 0.2126F * c.x() + 0.7152F * c.y() + 0.0722F * c.z();
}

}  // namespace pomeseg::sim
