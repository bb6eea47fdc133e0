/// @brief RgbdFrame: one aligned depth + colour frame with the arm's view of the camera pose.
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/pose.h"

#include <array>
#include <optional>

namespace pomeseg::core {

/// Threading: a plain value.
struct RgbdFrame {
  int index = 0;
  double stamp = 0.0;  ///< seconds
  ImageRgb8 color;     ///< empty when the source has no colour
  ImageU16 depth;      ///< raw units; metres = raw * intrinsics.depthScale
  CameraIntrinsics intrinsics;
  std::optional<ImageU16> labels;               ///< ground-truth instance ids (simulation only)
  std::optional<Pose> reportedPose;             ///< camera optical frame in base, from the arm's FK
  std::optional<std::array<double, 7>> joints;  ///< the arm's joints when the frame was taken
  std::optional<Pose> truePose;                 ///< simulation only: the pose without FK error
};

}  // namespace pomeseg::core
