#include "widgets/scan/frame_images.h"

#include "engine/core/color_map.h"

#include <algorithm>

namespace pomeseg::widgets {

QImage colorImage(const core::ImageRgb8& image) {
  if (image.empty() || image.channels != 3) {
    return {};
  }
  QImage out(image.width, image.height, QImage::Format_RGB888);
  for (int v = 0; v < image.height; ++v) {
    std::copy_n(&image.data[image.index(0, v)], static_cast<std::size_t>(image.width) * 3, out.scanLine(v));
  }
  return out;
}

QImage depthImage(const core::ImageU16& depth, double depthScale, double maxRange) {
  if (depth.empty()) {
    return {};
  }
  QImage out(depth.width, depth.height, QImage::Format_RGB888);
  for (int v = 0; v < depth.height; ++v) {
    uchar* line = out.scanLine(v);
    for (int u = 0; u < depth.width; ++u) {
      const std::uint16_t raw = depth.at(u, v);
      core::Rgb8 c{0, 0, 0};
      if (raw != 0) {
        c = core::viridis(1.0 - std::min(1.0, raw * depthScale / maxRange));
      }
      line[3 * u] = c.r;
      line[3 * u + 1] = c.g;
      line[3 * u + 2] = c.b;
    }
  }
  return out;
}

}  // namespace pomeseg::widgets
