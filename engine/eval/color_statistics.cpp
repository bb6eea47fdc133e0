#include "engine/eval/color_statistics.h"

#include "engine/perception/color_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pomeseg::eval {

double reportedHueDegrees(float hueFraction) {
  const double deg = 360.0 * hueFraction;
  return deg >= 300.0 ? deg - 360.0 : deg;
}

ColorPopulation::ColorPopulation(std::string name,
                                 std::vector<std::pair<std::string, perception::ColorFilterOptions>> filters)
    : name_(std::move(name)), filters_(std::move(filters)), kept_(filters_.size(), 0) {
  bins_[0].assign(kHueBins, 0);
  bins_[1].assign(kBins, 0);
  bins_[2].assign(kBins, 0);
}

void ColorPopulation::add(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const Eigen::Vector3f hsv = perception::rgbToHsv({r, g, b});
  const int hue = std::clamp(static_cast<int>((reportedHueDegrees(hsv.x()) + 60.0) / 10.0), 0, kHueBins - 1);
  ++bins_[0][hue];
  ++bins_[1][std::clamp(static_cast<int>(hsv.y() * kBins), 0, kBins - 1)];
  ++bins_[2][std::clamp(static_cast<int>(hsv.z() * kBins), 0, kBins - 1)];
  for (std::size_t f = 0; f < filters_.size(); ++f) {
    const auto& filter = filters_[f].second;
    const bool kept =
        filter.enabled && filter.learned ? filter.learned->keeps({r, g, b}) : perception::hsvModelsKeep(hsv, filter);
    kept_[f] += kept ? 1 : 0;
  }
  ++count_;
}

void ColorPopulation::merge(const ColorPopulation& other) {
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < bins_[c].size(); ++i) {
      bins_[c][i] += other.bins_[c][i];
    }
  }
  for (std::size_t f = 0; f < kept_.size() && f < other.kept_.size(); ++f) {
    kept_[f] += other.kept_[f];
  }
  count_ += other.count_;
}

std::vector<double> ColorPopulation::histogram(int channel) const {
  const auto& b = bins_.at(static_cast<std::size_t>(channel));
  std::vector<double> share(b.size(), 0.0);
  if (count_ > 0) {
    std::transform(b.begin(), b.end(), share.begin(),
                   [&](std::size_t n) { return static_cast<double>(n) / static_cast<double>(count_); });
  }
  return share;
}

double ColorPopulation::binLow(int channel, int i) {
  return channel == 0 ? -60.0 + 10.0 * i : 1.0 * i / kBins;
}

double ColorPopulation::quantile(int channel, double q) const {
  if (count_ == 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto& b = bins_.at(static_cast<std::size_t>(channel));
  const double width = channel == 0 ? 10.0 : 1.0 / kBins;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
  double below = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto n = static_cast<double>(b[i]);
    if (n > 0.0 && below + n >= target) {
      return binLow(channel, static_cast<int>(i)) + width * (target - below) / n;  // linear within the bin
    }
    below += n;
  }
  return binLow(channel, static_cast<int>(b.size()) - 1) + width;
}

double ColorPopulation::keptShare(std::size_t filter) const {
  if (count_ == 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return static_cast<double>(kept_.at(filter)) / static_cast<double>(count_);
}

std::vector<std::pair<std::string, perception::ColorFilterOptions>> presetColorFilters() {
  std::vector<std::pair<std::string, perception::ColorFilterOptions>> out;
  for (const auto& name : perception::colorFilterPresetNames()) {
    out.emplace_back(name, *perception::colorFilterPreset(name));
  }
  return out;
}

void addBoxedPixels(const core::ImageRgb8& image, const std::vector<std::array<int, 4>>& boxes,
                    const std::vector<std::array<int, 4>>& allBoxes, double shrink, int stride, ColorPopulation& inside,
                    ColorPopulation& outside) {
  const auto pixel = [&](ColorPopulation& into) {
    return [&image, &into](int u, int v) { into.add(image.at(u, v, 0), image.at(u, v, 1), image.at(u, v, 2)); };
  };
  perception::forEachBoxedPixel(image, boxes, allBoxes, shrink, stride, pixel(inside), pixel(outside));
}

}  // namespace pomeseg::eval
