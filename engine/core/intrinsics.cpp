#include "engine/core/intrinsics.h"

#include <cmath>

namespace pomeseg::core {

std::optional<std::string> CameraIntrinsics::problem() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    return "width and height must be 1..16384 (got " + std::to_string(width) + " x " + std::to_string(height) + ")";
  }
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"fx", fx}, {"fy", fy}, {"depth_scale", depthScale}}) {
    if (!std::isfinite(value) || value <= 0.0) {
      return std::string(name) + " must be a positive number (got " + std::to_string(value) + ")";
    }
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    return "cx and cy must be finite";
  }
  return std::nullopt;
}

CameraIntrinsics sr300Intrinsics() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 475.9;
  k.fy = 475.9;
  k.cx = 310.7;
  k.cy = 245.2;
  k.depthScale = 0.000124986647;
  return k;
}

}  // namespace pomeseg::core
