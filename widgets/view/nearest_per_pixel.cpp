#include "widgets/view/nearest_per_pixel.h"

#include <Eigen/Core>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace pomeseg::widgets {

std::vector<std::uint32_t> nearestPerPixel(const float* xyz, std::size_t count,
                                           const annotation::ScreenProjection& projection) {
  const int width = std::max(1, projection.width);
  const int height = std::max(1, projection.height);
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // One word per pixel: the depth's order-preserving bits above the point's index, so the smallest word is the nearest
  // point (the lower index on a tie) and each point costs one read and at most one write.
  constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
  std::vector<std::uint64_t> best(pixels, kNone);
  // NDC z = clip z / clip w grows with the distance from the camera for perspective and parallel projections alike
  // (for any clipping range), so it orders the points of one pixel; the clipping range need not be final yet.
  const Eigen::Matrix4f m = projection.worldToClip.cast<float>();
  const float halfWidth = 0.5F * static_cast<float>(width);
  const float halfHeight = 0.5F * static_cast<float>(height);
  for (std::size_t i = 0; i < count; ++i) {
    const float x = xyz[3 * i];
    const float y = xyz[3 * i + 1];
    const float z = xyz[3 * i + 2];
    const float w = m(3, 0) * x + m(3, 1) * y + m(3, 2) * z + m(3, 3);
    if (!(w > 1e-9F)) {
      continue;  // behind the camera, or NaN
    }
    const float inverse = 1.0F / w;
    const float column = (m(0, 0) * x + m(0, 1) * y + m(0, 2) * z + m(0, 3)) * inverse * halfWidth + halfWidth;
    const float row = (m(1, 0) * x + m(1, 1) * y + m(1, 2) * z + m(1, 3)) * inverse * halfHeight + halfHeight;
    if (!(column >= 0.0F && column < static_cast<float>(width) && row >= 0.0F && row < static_cast<float>(height))) {
      continue;  // outside the viewport, or NaN
    }
    const float depth = (m(2, 0) * x + m(2, 1) * y + m(2, 2) * z + m(2, 3)) * inverse;
    if (std::isnan(depth)) {
      continue;
    }
    const std::size_t pixel =
        static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(column);
    const auto bits = std::bit_cast<std::uint32_t>(depth);
    const std::uint32_t ordered = (bits & 0x80000000U) != 0 ? ~bits : bits | 0x80000000U;  // floats' order as integers
    const std::uint64_t word = (static_cast<std::uint64_t>(ordered) << 32U) | static_cast<std::uint64_t>(i);
    best[pixel] = std::min(best[pixel], word);
  }
  std::vector<std::uint32_t> kept;
  for (const std::uint64_t word : best) {
    if (word != kNone) {
      kept.push_back(static_cast<std::uint32_t>(word & 0xFFFFFFFFU));
    }
  }
  return kept;
}

}  // namespace pomeseg::widgets
