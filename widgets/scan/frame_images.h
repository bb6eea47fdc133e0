/// @brief A camera frame's colour and depth images as QImages for the Camera dock.
#pragma once

#include "engine/core/image.h"

#include <QImage>

namespace pomeseg::widgets {

/// An 8-bit RGB image (null for an empty or non-RGB image).
[[nodiscard]] QImage colorImage(const core::ImageRgb8& image);
/// False-colour depth (viridis, near = yellow; 0 = no depth: black), `maxRange` m at the far end.
[[nodiscard]] QImage depthImage(const core::ImageU16& depth, double depthScale, double maxRange = 1.5);

}  // namespace pomeseg::widgets
