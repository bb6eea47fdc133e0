#include "widgets/view/nearest_per_pixel.h"

#include <Eigen/Core>

#include <algorithm>
#include <limits>

namespace pomeseg::widgets {

std::vector<std::uint32_t> nearestPerPixel(const float* xyz, std::size_t count,
                                           const annotation::ScreenProjection& projection) {
  const int width = std::max(1, projection.width);
  const int height = std::max(1, projection.height);
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<float> nearest(pixels, std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> winner(pixels, kNone);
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
    const std::size_t pixel =
        static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(column);
    if (depth < nearest[pixel]) {
      nearest[pixel] = depth;
      winner[pixel] = static_cast<std::uint32_t>(i);
    }
  }
  std::vector<std::uint32_t> kept;
  for (const std::uint32_t index : winner) {
    if (index != kNone) {
      kept.push_back(index);
    }
  }
  return kept;
}

}  // namespace pomeseg::widgets
