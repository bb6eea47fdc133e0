// Depth smoothing of a view: noise on a flat surface shrinks, a depth jump stays sharp, no-depth pixels stay
// no-depth and never leak, and switched off it changes nothing.
#include "engine/perception/depth_smoothing.h"

#include "engine/core/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::perception {
namespace {

constexpr double kUnit = 0.001;  // 1 mm per raw unit

/// A 60 x 40 view: a plate at 1.4 m on the left, a wall at 1.6 m on the right (from u = 30), noisy by sigma, and a
/// no-depth hole.
core::ImageU16 noisyStep(double sigma, std::uint64_t seed) {
  core::Rng rng(seed);
  core::ImageU16 d(60, 40, 1, 0);
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 60; ++u) {
      const double z = (u < 30 ? 1.4 : 1.6) + rng.normal(0.0, sigma);
      d.at(u, v) = static_cast<std::uint16_t>(std::lround(z / kUnit));
    }
  }
  for (int v = 18; v < 22; ++v) {
    for (int u = 10; u < 14; ++u) {
      d.at(u, v) = 0;
    }
  }
  return d;
}

double plateSigma(const core::ImageU16& d) {
  double sum = 0;
  double sum2 = 0;
  int n = 0;
  for (int v = 3; v < 37; ++v) {
    for (int u = 16; u < 27; ++u) {
      const double z = d.at(u, v) * kUnit;
      sum += z;
      sum2 += z * z;
      ++n;
    }
  }
  const double mean = sum / n;
  return std::sqrt(sum2 / n - mean * mean);
}

TEST(DepthSmoothing, ShrinksNoiseKeepsJumpsAndHoles) {
  const double sigma = 0.007;  // the D435's at 1.4 m
  const core::ImageU16 raw = noisyStep(sigma, 3);
  const core::ImageU16 smooth = smoothDepth(raw, kUnit, {3.0 * sigma, 1.5});
  EXPECT_LT(plateSigma(smooth), 0.5 * plateSigma(raw)) << "noise on the plate shrinks";
  for (int v = 0; v < 40; ++v) {
    EXPECT_LT(std::abs(smooth.at(29, v) * kUnit - 1.4), 0.03) << "the plate's edge stays on the plate, row " << v;
    EXPECT_LT(std::abs(smooth.at(30, v) * kUnit - 1.6), 0.03) << "the wall's edge stays on the wall, row " << v;
  }
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 60; ++u) {
      EXPECT_EQ(smooth.at(u, v) == 0, raw.at(u, v) == 0) << "no-depth stays no-depth and nothing becomes it";
    }
  }
  // The hole's neighbours are not pulled towards the far plane that stands in for no depth.
  EXPECT_LT(std::abs(smooth.at(9, 20) * kUnit - 1.4), 0.03);
  EXPECT_EQ(smoothDepth(raw, kUnit, {0.0, 1.5}), raw) << "off: unchanged";
  EXPECT_TRUE(smoothDepth(core::ImageU16(), kUnit, {0.02, 1.5}).empty());
}

}  // namespace
}  // namespace pomeseg::perception
