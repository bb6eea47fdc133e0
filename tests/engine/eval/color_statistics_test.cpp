// Colour statistics: histograms and quantiles of known colours, what the filter presets keep, pixels inside box
// ellipses and outside every box.
#include "engine/eval/color_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::eval {
namespace {

TEST(ColorStatistics, HueIsReportedWithRedsTogether) {
  EXPECT_NEAR(reportedHueDegrees(0.F), 0.0, 1e-9);
  EXPECT_NEAR(reportedHueDegrees(350.F / 360.F), -10.0, 1e-4);
  EXPECT_NEAR(reportedHueDegrees(120.F / 360.F), 120.0, 1e-4);
}

TEST(ColorStatistics, QuantilesHistogramsAndKeptShares) {
  ColorPopulation p("test", presetColorFilters());
  for (int i = 0; i < 300; ++i) {
    p.add(150, 30, 30);  // apple red: hue 0, S 0.8, V 0.59
  }
  for (int i = 0; i < 100; ++i) {
    p.add(40, 120, 30);  // leaf green: hue ≈ 113
  }
  EXPECT_EQ(p.count(), 400U);
  EXPECT_NEAR(p.quantile(0, 0.5), 5.0, 5.0) << "the median is in the red bin";
  EXPECT_GT(p.quantile(0, 0.9), 110.0);
  EXPECT_LT(p.quantile(0, 0.9), 120.0);
  double sum = 0.0;
  for (const double s : p.histogram(1)) {
    sum += s;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(p.histogram(0)[6], 0.75, 1e-12) << "bin 6 is 0..10 degrees";
  const auto& filters = p.filters();
  for (std::size_t f = 0; f < filters.size(); ++f) {
    if (filters[f].first == "red" || filters[f].first == "apples") {
      EXPECT_NEAR(p.keptShare(f), 0.75, 1e-12) << filters[f].first << " keeps the reds, not the leaf";
    }
    if (filters[f].first == "green") {
      EXPECT_NEAR(p.keptShare(f), 0.0, 1e-12);
    }
  }
  ColorPopulation empty("empty", presetColorFilters());
  EXPECT_TRUE(std::isnan(empty.quantile(0, 0.5)));
  EXPECT_TRUE(std::isnan(empty.keptShare(0)));
  empty.merge(p);
  EXPECT_EQ(empty.count(), 400U);
  EXPECT_NEAR(empty.keptShare(0), p.keptShare(0), 1e-12);
}

TEST(ColorStatistics, BoxEllipsesAndTheOutside) {
  core::ImageRgb8 image(40, 20, 3, 0);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) {
      const bool apple = u >= 10 && u <= 19 && v >= 5 && v <= 14;
      image.at(u, v, 0) = apple ? 200 : 40;
      image.at(u, v, 1) = apple ? 20 : 120;
      image.at(u, v, 2) = apple ? 20 : 30;
    }
  }
  ColorPopulation inside("in", presetColorFilters());
  ColorPopulation outside("out", presetColorFilters());
  addBoxedPixels(image, {{10, 5, 19, 14}}, {{10, 5, 19, 14}, {30, 0, 39, 19}}, 1.0, 1, inside, outside);
  EXPECT_GT(inside.count(), 50U) << "the inscribed ellipse of a 10 x 10 box (pi 4.5^2 = 64)";
  EXPECT_LT(inside.count(), 100U) << "not its corners";
  EXPECT_EQ(outside.count(), 40U * 20U - 100U - 200U) << "outside every box, at stride 1";
  EXPECT_NEAR(inside.quantile(0, 0.5), 5.0, 5.0);
  EXPECT_GT(outside.quantile(0, 0.5), 100.0);
  ColorPopulation smaller("in", presetColorFilters());
  ColorPopulation ignored("out", presetColorFilters());
  addBoxedPixels(image, {{10, 5, 19, 14}}, {}, 0.5, 4, smaller, ignored);
  EXPECT_LT(smaller.count(), inside.count() / 2) << "shrinking the ellipse";
  EXPECT_EQ(ignored.count(), 10U * 5U) << "every 4th pixel in x and y";
}

}  // namespace
}  // namespace pomeseg::eval
