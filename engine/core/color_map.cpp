#include "engine/core/color_map.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pomeseg::core {

Rgb8 viridis(double t) {
  static constexpr std::array<std::array<double, 3>, 5> stops{
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (stops.size() - 1);
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - static_cast<double>(k);
  const auto mix = [&](std::size_t c) {
    return static_cast<std::uint8_t>(std::lround(stops[k][c] + f * (stops[k + 1][c] - stops[k][c])));
  };
  return {mix(0), mix(1), mix(2)};
}

Rgb8 categoricalColor(int label) {
  static constexpr std::array<Rgb8, 12> palette{{{230, 25, 75},
                                                 {60, 180, 75},
                                                 {255, 225, 25},
                                                 {0, 130, 200},
                                                 {245, 130, 48},
                                                 {145, 30, 180},
                                                 {70, 240, 240},
                                                 {240, 50, 230},
                                                 {210, 245, 60},
                                                 {250, 190, 212},
                                                 {0, 128, 128},
                                                 {170, 110, 40}}};
  if (label < 0) {
    return {150, 150, 150};
  }
  return palette[static_cast<std::size_t>(label) % palette.size()];
}

}  // namespace pomeseg::core
