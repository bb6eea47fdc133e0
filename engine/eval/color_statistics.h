/// @brief Colour statistics of labelled pixels (apple skin, leaves): HSV histograms, quantiles, and what a filter
/// keeps.
#pragma once

#include "engine/core/image.h"
#include "engine/perception/color_filter.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pomeseg::eval {

/// Hue is reported in degrees on [-60, 300): reds either side of 0 stay together, then yellow (≈ 50), green (≈ 100).
[[nodiscard]] double reportedHueDegrees(float hueFraction);

/// HSV histograms of one population of pixels, and how many of them each named colour filter keeps.
/// Threading: a plain value; fill from one thread (or fill several and merge).
class ColorPopulation {
 public:
  static constexpr int kHueBins = 36;  ///< 10° each, from -60°
  static constexpr int kBins = 20;     ///< saturation and value: 0.05 each

  /// `filters` are the colour filters to count (e.g. the presets); their names label the counts.
  ColorPopulation(std::string name, std::vector<std::pair<std::string, perception::ColorFilterOptions>> filters);

  void add(std::uint8_t r, std::uint8_t g, std::uint8_t b);
  void merge(const ColorPopulation& other);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::size_t count() const { return count_; }
  /// Share of the pixels in each bin (sums to 1; zeros when empty). channel: 0 hue, 1 saturation, 2 value.
  [[nodiscard]] std::vector<double> histogram(int channel) const;
  /// The q-quantile (0..1) of a channel from its histogram (bin resolution; hue in reported degrees, S and V 0..1).
  [[nodiscard]] double quantile(int channel, double q) const;
  /// Share of the pixels the i-th filter keeps (NaN when empty).
  [[nodiscard]] double keptShare(std::size_t filter) const;
  [[nodiscard]] const std::vector<std::pair<std::string, perception::ColorFilterOptions>>& filters() const {
    return filters_;
  }
  /// The lower edge of bin `i` of a channel (hue in degrees).
  [[nodiscard]] static double binLow(int channel, int i);

 private:
  std::string name_;
  std::vector<std::pair<std::string, perception::ColorFilterOptions>> filters_;
  std::array<std::vector<std::size_t>, 3> bins_;
  std::vector<std::size_t> kept_;
  std::size_t count_ = 0;
};

/// The presets of perception::colorFilterPresetNames(), for ColorPopulation.
[[nodiscard]] std::vector<std::pair<std::string, perception::ColorFilterOptions>> presetColorFilters();

/// Adds the pixels of `image` inside the ellipses inscribed in `boxes` (each semi-axis scaled by `shrink`, so corners
/// and rims — background and shaded limb — stay out) to `inside`, and every `stride`-th pixel (in x and y) outside
/// every box of `allBoxes` to `outside`. Boxes are {x0, y0, x1, y1}, inclusive.
void addBoxedPixels(const core::ImageRgb8& image, const std::vector<std::array<int, 4>>& boxes,
                    const std::vector<std::array<int, 4>>& allBoxes, double shrink, int stride, ColorPopulation& inside,
                    ColorPopulation& outside);

}  // namespace pomeseg::eval
