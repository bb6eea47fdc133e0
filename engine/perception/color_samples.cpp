#include "engine/perception/color_samples.h"

#include "engine/core/error.h"

#include <algorithm>

namespace pomeseg::perception {

void forEachBoxedPixel(const core::ImageRgb8& image, const std::vector<PixelBox>& boxes,
                       const std::vector<PixelBox>& allBoxes, double shrink, int stride,
                       const std::function<void(int, int)>& inside, const std::function<void(int, int)>& outside) {
  for (const auto& [x0, y0, x1, y1] : boxes) {
    const double cx = 0.5 * (x0 + x1);
    const double cy = 0.5 * (y0 + y1);
    const double ax = std::max(0.5, 0.5 * (x1 - x0) * shrink);
    const double ay = std::max(0.5, 0.5 * (y1 - y0) * shrink);
    for (int v = std::max(0, y0); v <= std::min(image.height - 1, y1); ++v) {
      for (int u = std::max(0, x0); u <= std::min(image.width - 1, x1); ++u) {
        const double du = (u - cx) / ax;
        const double dv = (v - cy) / ay;
        if (du * du + dv * dv <= 1.0) {
          inside(u, v);
        }
      }
    }
  }
  const int step = std::max(1, stride);
  for (int v = 0; v < image.height; v += step) {
    for (int u = 0; u < image.width; u += step) {
      const bool boxed = std::any_of(allBoxes.begin(), allBoxes.end(), [&](const PixelBox& b) {
        return u >= b[0] && u <= b[2] && v >= b[1] && v <= b[3];
      });
      if (!boxed) {
        outside(u, v);
      }
    }
  }
}

namespace {
core::Rgb8 pixelOf(const core::ImageRgb8& image, int u, int v) {
  return {image.at(u, v, 0), image.at(u, v, 1), image.at(u, v, 2)};
}
}  // namespace

ColorSamples samplesFromBoxes(const core::ImageRgb8& image, const std::vector<PixelBox>& fruitBoxes,
                              const std::vector<PixelBox>& allBoxes, double shrink, int stride) {
  ColorSamples s;
  forEachBoxedPixel(
      image, fruitBoxes, allBoxes, shrink, stride, [&](int u, int v) { s.fruit.push_back(pixelOf(image, u, v)); },
      [&](int u, int v) { s.background.push_back(pixelOf(image, u, v)); });
  return s;
}

ColorSamples samplesFromMask(const core::ImageRgb8& image, const core::ImageRgb8& mask, int stride) {
  if (mask.width != image.width || mask.height != image.height) {
    throw core::InputError("mask", "its size (" + std::to_string(mask.width) + "x" + std::to_string(mask.height) +
                                       ") is not the image's (" + std::to_string(image.width) + "x" +
                                       std::to_string(image.height) + ")");
  }
  ColorSamples s;
  const int step = std::max(1, stride);
  for (int v = 0; v < image.height; v += step) {
    for (int u = 0; u < image.width; u += step) {
      (mask.at(u, v, 0) != 0 || mask.at(u, v, 1) != 0 || mask.at(u, v, 2) != 0 ? s.fruit : s.background)
          .push_back(pixelOf(image, u, v));
    }
  }
  return s;
}

ColorSamples samplesFromLabelledCloud(const core::PointCloud& cloud, const core::PointLabels& labels,
                                      std::uint16_t fruitClass) {
  if (!cloud.hasColors()) {
    throw core::InputError("labelled cloud", "it has no colour to learn from");
  }
  if (labels.size() != cloud.size()) {
    throw core::InputError("labelled cloud",
                           std::to_string(labels.size()) + " labels for " + std::to_string(cloud.size()) + " points");
  }
  ColorSamples s;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (labels.classes[i] == fruitClass) {
      s.fruit.push_back(cloud.colors[i]);
    } else if (labels.classes[i] != 0) {
      s.background.push_back(cloud.colors[i]);
    }
  }
  return s;
}

}  // namespace pomeseg::perception
