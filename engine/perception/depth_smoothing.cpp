#include "engine/perception/depth_smoothing.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace pomeseg::perception {

core::ImageU16 smoothDepth(const core::ImageU16& raw, double depthScale, const DepthSmoothingOptions& options) {
  if (!(options.rangeSigma > 0.0) || raw.empty() || !(depthScale > 0.0)) {
    return raw;
  }
  // No-depth pixels become a far plane (1 km): with a range σ of millimetres their weight is exactly 0.
  constexpr float kFar = 1000.F;
  cv::Mat metres(raw.height, raw.width, CV_32F);
  for (int v = 0; v < raw.height; ++v) {
    auto* row = metres.ptr<float>(v);
    for (int u = 0; u < raw.width; ++u) {
      const std::uint16_t d = raw.at(u, v);
      row[u] = d == 0 ? kFar : static_cast<float>(d * depthScale);
    }
  }
  cv::Mat smoothed;
  cv::bilateralFilter(metres, smoothed, 5, options.rangeSigma, options.spatialSigma);
  core::ImageU16 out(raw.width, raw.height, 1, 0);
  for (int v = 0; v < raw.height; ++v) {
    const auto* row = smoothed.ptr<float>(v);
    for (int u = 0; u < raw.width; ++u) {
      if (raw.at(u, v) == 0) {
        continue;
      }
      const double value = std::round(row[u] / depthScale);
      out.at(u, v) = static_cast<std::uint16_t>(std::clamp(value, 1.0, 65534.0));
    }
  }
  return out;
}

}  // namespace pomeseg::perception
