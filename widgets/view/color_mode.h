/// @brief ColorMode: how the 3D view colours points (RGB, height, uniform).
#pragma once

#include <QString>

#include <optional>

namespace pomeseg::widgets {

enum class ColorMode {
  Rgb,      ///< the cloud's own colour (falls back to height when it has none)
  Height,   ///< z (or -y in the camera convention) through a perceptual colour map
  Uniform,  ///< one colour for every point
};

[[nodiscard]] QString colorModeName(ColorMode mode);  ///< "rgb", "height", "uniform"
[[nodiscard]] std::optional<ColorMode> colorModeFromName(const QString& name);

/// Which way is up when the camera is reset.
enum class UpAxis {
  PlusZ,   ///< robot base frame, scenes and maps (z up)
  MinusY,  ///< camera optical frame (x right, y down, z forward): sensor clouds
};

}  // namespace pomeseg::widgets
