#include "engine/core/color_map.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pomeseg::core {

namespace {

Rgb8 interpolate(const std::array<std::array<double, 3>, 5>& stops, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (stops.size() - 1);
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - static_cast<double>(k);
  const auto mix = [&](std::size_t c) {
    return static_cast<std::uint8_t>(std::lround(stops[k][c] + f * (stops[k + 1][c] - stops[k][c])));
  };
  return {mix(0), mix(1), mix(2)};
}

}  // namespace

Rgb8 viridis(double t) {
  static constexpr std::array<std::array<double, 3>, 5> stops{
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  return interpolate(stops, t);
}

Rgb8 magma(double t) {
  static constexpr std::array<std::array<double, 3>, 5> stops{
      {{0, 0, 4}, {81, 18, 124}, {183, 55, 121}, {252, 137, 97}, {252, 253, 191}}};
  return interpolate(stops, t);
}

Rgb8 scalarColor(ScalarPalette palette, double t) {
  return palette == ScalarPalette::Magma ? magma(t) : viridis(t);
}

namespace {

constexpr std::array<Rgb8, 12> kPalette{{{230, 25, 75},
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

double distance(const Rgb8& a, const Rgb8& b) {
  const double dr = static_cast<double>(a.r) - b.r;
  const double dg = static_cast<double>(a.g) - b.g;
  const double db = static_cast<double>(a.b) - b.b;
  return std::sqrt(dr * dr + dg * dg + db * db);
}

}  // namespace

Rgb8 categoricalColor(int label) {
  if (label < 0) {
    return {150, 150, 150};
  }
  return kPalette[static_cast<std::size_t>(label) % kPalette.size()];
}

std::vector<Rgb8> paletteAvoiding(const std::vector<Rgb8>& reserved, double minDistance) {
  std::vector<Rgb8> out;
  for (const Rgb8& c : kPalette) {
    if (std::all_of(reserved.begin(), reserved.end(), [&](const Rgb8& r) { return distance(c, r) >= minDistance; })) {
      out.push_back(c);
    }
  }
  return out.empty() ? std::vector<Rgb8>(kPalette.begin(), kPalette.end()) : out;
}

}  // namespace pomeseg::core
