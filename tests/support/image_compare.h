/// @brief Image checks for GUI tests: pixel probes, baseline comparison with tolerance, saved failures.
#pragma once

#include "engine/core/color_map.h"

#include <QColor>
#include <QImage>

#include <string>

namespace pomeseg::test {

struct ImageDifference {
  double fractionDifferent = 1.0;  ///< share of pixels whose largest channel difference exceeds the tolerance
  int maxChannelDifference = 255;
  bool sizeMismatch = true;
};

[[nodiscard]] ImageDifference compareImages(const QImage& actual, const QImage& expected, int channelTolerance);

/// True when every channel of `actual` is within `tolerance` of `expected`.
[[nodiscard]] bool colorNear(const QColor& actual, const QColor& expected, int tolerance);

/// How many pixels of `image` are colorNear `expected`.
[[nodiscard]] int pixelsNear(const QImage& image, const QColor& expected, int tolerance);

/// Saves `image` as <build>/test-failures/<name>.png and returns the path (for messages).
std::string saveForInspection(const QImage& image, const std::string& name);

/// Compares `actual` with tests/<baselineDir>/<name>.png. On a mismatch saves the actual image
/// and a difference image beside the other failures and returns a message naming them; returns
/// "" on success. With POMESEG_UPDATE_BASELINES=1 the baseline is (re)written instead.
[[nodiscard]] std::string checkAgainstBaseline(const QImage& actual, const std::string& baselineDir,
                                               const std::string& name, int channelTolerance = 24,
                                               double maxFractionDifferent = 0.01);

/// How many distinct colours (each channel quantised to 16 levels, every second pixel) an image
/// holds: a blank panel has one or two.
[[nodiscard]] int distinctColours(const QImage& image);

/// Pixels of the view's right-edge strip (x from 80 %, y from 12 % to 88 %: where the in-view colour bar sits) within
/// 20 of some colour of `palette` (sampled every 5 %).
[[nodiscard]] int scalarBarPixels(const QImage& image, core::ScalarPalette palette);

/// Share of pixels not within `tolerance` of `background`.
[[nodiscard]] double foregroundFraction(const QImage& image, const QColor& background, int tolerance = 12);

}  // namespace pomeseg::test
