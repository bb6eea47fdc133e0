/// @brief Labelled colours for colour models: pixels inside fruit boxes or masks and outside every box, points of
/// labelled clouds.
#pragma once

#include "engine/core/image.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/perception/learned_color_model.h"

#include <array>
#include <functional>
#include <vector>

namespace pomeseg::perception {

/// A box {x0, y0, x1, y1} in pixels, corners inclusive.
using PixelBox = std::array<int, 4>;

/// Calls `inside(u, v)` for the pixels of the ellipses inscribed in `boxes` (each semi-axis scaled by `shrink`, so
/// corners and rims — background and the shaded limb — stay out) and `outside(u, v)` for every `stride`-th pixel
/// (in x and y) outside every box of `allBoxes`.
void forEachBoxedPixel(const core::ImageRgb8& image, const std::vector<PixelBox>& boxes,
                       const std::vector<PixelBox>& allBoxes, double shrink, int stride,
                       const std::function<void(int, int)>& inside, const std::function<void(int, int)>& outside);

/// Fruit colours from the ellipses of `fruitBoxes`, background from every `stride`-th pixel outside all of
/// `allBoxes` (boxes of other classes, e.g. unlabelled detections, count as neither).
[[nodiscard]] ColorSamples samplesFromBoxes(const core::ImageRgb8& image, const std::vector<PixelBox>& fruitBoxes,
                                            const std::vector<PixelBox>& allBoxes, double shrink, int stride);

/// Fruit where `mask` (the image's size; grey masks are read as RGB) is non-zero in any channel, background elsewhere;
/// every `stride`-th pixel. Throws core::InputError when the sizes differ.
[[nodiscard]] ColorSamples samplesFromMask(const core::ImageRgb8& image, const core::ImageRgb8& mask, int stride);

/// Points of class `fruitClass` are fruit, points of any other labelled class background; unlabelled points and
/// points without colour count as neither. Throws core::InputError when the cloud has no colour or the label count
/// differs from the point count.
[[nodiscard]] ColorSamples samplesFromLabelledCloud(const core::PointCloud& cloud, const core::PointLabels& labels,
                                                    std::uint16_t fruitClass);

}  // namespace pomeseg::perception
