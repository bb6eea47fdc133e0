// The SR300 noise model, measured on rendered frames against its documented parameters.
#include "engine/sim/sr300_simulator.h"
#include "tests/engine/sim/sim_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::sim {
namespace {

struct Stats {
  double mean = 0;
  double sigma = 0;
  std::size_t valid = 0;
  std::size_t total = 0;
};

/// Depth statistics of the central 200 x 160 pixels (in metres).
Stats centreStats(const RenderedFrame& f, const core::CameraIntrinsics& k) {
  Stats s;
  double sum = 0;
  double sum2 = 0;
  for (int v = 160; v < 320; ++v) {
    for (int u = 220; u < 420; ++u) {
      ++s.total;
      const auto raw = f.depth.at(u, v);
      if (raw == 0) {
        continue;
      }
      const double err = raw * k.depthScale - f.trueDepth.at(u, v);
      sum += err;
      sum2 += err * err;
      ++s.valid;
    }
  }
  s.mean = sum / static_cast<double>(s.valid);
  s.sigma = std::sqrt(sum2 / static_cast<double>(s.valid) - s.mean * s.mean);
  return s;
}

class Sr300Noise : public testing::TestWithParam<double> {};

TEST_P(Sr300Noise, DepthNoiseFollowsKzSquared) {
  const double z = GetParam();
  const Sr300Simulator sensor(test::plateScene(z), core::sr300Intrinsics(), test::independentNoise(),
                              test::indoorLight());
  const RenderedFrame f = sensor.render(test::frontCamera(), 11);
  const Stats s = centreStats(f, sensor.intrinsics());
  const double expected = sensor.noise().depthNoiseK * z * z;
  const double quantisation = sensor.intrinsics().depthScale / std::sqrt(12.0);
  EXPECT_NEAR(s.sigma, std::hypot(expected, quantisation), 0.05 * expected) << "z = " << z;
  EXPECT_LT(std::abs(s.mean), 0.1 * expected + 2e-5) << "depth must be unbiased";
  EXPECT_GT(static_cast<double>(s.valid) / static_cast<double>(s.total),
            0.99);  // frontal, mid-grey: almost no dropouts
}

INSTANTIATE_TEST_SUITE_P(Distances, Sr300Noise, testing::Values(0.3, 0.5, 0.8, 1.2));

/// Standard deviation of the mean depth error of 16 x 16 pixel blocks in the centre: for independent noise it is
/// σ / 16; a ripple correlated over ~24 px keeps most of its own σ.
double blockMeanSigma(const RenderedFrame& f, const core::CameraIntrinsics& k) {
  std::vector<double> means;
  for (int v0 = 80; v0 + 16 <= 400; v0 += 16) {
    for (int u0 = 160; u0 + 16 <= 480; u0 += 16) {
      double sum = 0;
      int n = 0;
      for (int v = v0; v < v0 + 16; ++v) {
        for (int u = u0; u < u0 + 16; ++u) {
          if (f.depth.at(u, v) != 0) {
            sum += f.depth.at(u, v) * k.depthScale - f.trueDepth.at(u, v);
            ++n;
          }
        }
      }
      means.push_back(sum / std::max(n, 1));
    }
  }
  double m = 0;
  for (const double x : means) {
    m += x / static_cast<double>(means.size());
  }
  double var = 0;
  for (const double x : means) {
    var += (x - m) * (x - m) / static_cast<double>(means.size());
  }
  return std::sqrt(var);
}

TEST(Sr300Model, DepthNoiseIsSpatiallyCorrelatedAndBiasedWithRangeAndIncidence) {
  const double z = 0.8;
  const SensorNoise noise;  // the defaults: ripple and biases on
  const Sr300Simulator rippled(test::plateScene(z), core::sr300Intrinsics(), noise, test::indoorLight());
  const Sr300Simulator independent(test::plateScene(z), core::sr300Intrinsics(), test::independentNoise(),
                                   test::indoorLight());
  const double sigma = noise.depthNoiseK * z * z;
  const RenderedFrame a = rippled.render(test::frontCamera(), 21);
  const RenderedFrame b = independent.render(test::frontCamera(), 21);
  const double correlated = blockMeanSigma(a, rippled.intrinsics());
  const double uncorrelated = blockMeanSigma(b, independent.intrinsics());
  std::cout << "[ measured ] block-mean sigma " << correlated / sigma << " sigma (ripple), " << uncorrelated / sigma
            << " sigma (independent)\n";
  EXPECT_GT(correlated, 0.5 * noise.correlatedNoiseRatio * sigma) << "the ripple survives averaging over a block";
  EXPECT_LT(uncorrelated, 0.15 * sigma) << "independent noise averages out (1/16 in theory)";
  // Bias: frontal, the mean error is rangeBiasK z^2; at 60 degrees incidence incidenceBiasK z^2 (1 - cos) more.
  const Stats frontal = centreStats(a, rippled.intrinsics());
  EXPECT_NEAR(frontal.mean, noise.rangeBiasK * z * z, 0.3 * sigma) << "depth reads long with range";
  const Sr300Simulator tilted(test::plateScene(z, 60.0), core::sr300Intrinsics(), noise, test::indoorLight());
  const Stats oblique = centreStats(tilted.render(test::frontCamera(), 22), tilted.intrinsics());
  const double expected = noise.incidenceBiasK * 0.5;  // × z², with z varying over the tilted plate
  EXPECT_GT(oblique.mean - frontal.mean, 0.5 * expected * z * z) << "longer still on oblique surfaces";
  EXPECT_LT(oblique.mean - frontal.mean, 2.0 * expected * z * z);
}

TEST(Sr300Model, ReportedIntrinsicsAndColourRegistrationAreSlightlyOff) {
  // A vertical step between a dark and a light half at 0.6 m: the colour edge sits colorShiftU pixels off the label
  // edge, and a point seen through the reported intrinsics lands focalError off where the true optics put it.
  const SensorNoise noise;
  const Sr300Simulator sensor(test::plateScene(0.6), core::sr300Intrinsics(), noise, test::indoorLight());
  EXPECT_EQ(sensor.intrinsics().fx, core::sr300Intrinsics().fx) << "frames carry the reported intrinsics";
  auto scene = std::make_shared<Scene>(*test::plateScene(0.6));
  scene->objects.push_back(
      {2, ObjectClass::Apple, makeMaterial(Pattern::Metal, Eigen::Vector3f(0.8F, 0.1F, 0.1F), 0.F), "patch"});
  Shape patch = scene->shapes[0];
  patch.a = Eigen::Vector3f(0.599F, 0.F, 0.F);
  patch.radii = Eigen::Vector3f(0.1F, 0.1F, 0.F);
  patch.object = 1;
  scene->shapes.push_back(patch);
  const Sr300Simulator shifted(scene, core::sr300Intrinsics(), noise, test::indoorLight());
  const RenderedFrame f = shifted.render(test::frontCamera(), 5);
  const auto redAt = [&](int u, int v) { return f.color.at(u, v, 0) > 2 * f.color.at(u, v, 1); };
  // The patch's left edge in the labels, then in colour, along the middle row.
  const int row = 240;
  int labelEdge = -1;
  int colourEdge = -1;
  for (int u = 0; u < 640; ++u) {
    if (labelEdge < 0 && f.labels.at(u, row) == 2) {
      labelEdge = u;
    }
    if (colourEdge < 0 && redAt(u, row)) {
      colourEdge = u;
    }
  }
  ASSERT_GE(labelEdge, 0);
  EXPECT_EQ(labelEdge - colourEdge, noise.colorShiftU) << "colour shows what is colorShiftU pixels to the right";
  // The patch's width in pixels follows the true focal length: 0.2 m at 0.599 m × fx (1 + focalError).
  int width = 0;
  for (int u = 0; u < 640; ++u) {
    width += f.labels.at(u, row) == 2 ? 1 : 0;
  }
  const double expected = 0.2 / 0.599 * core::sr300Intrinsics().fx * (1.0 + noise.focalError);
  EXPECT_NEAR(width, expected, 1.5) << "nominal: " << 0.2 / 0.599 * core::sr300Intrinsics().fx;
}

TEST(Sr300Model, DepthIsQuantisedInSr300UnitsAndIdealWithoutNoise) {
  SensorNoise off;
  off.enabled = false;
  const Sr300Simulator sensor(test::plateScene(0.5), core::sr300Intrinsics(), off);
  const RenderedFrame f = sensor.render(test::frontCamera(), 1);
  const double unit = sensor.intrinsics().depthScale;
  EXPECT_NEAR(unit, 0.000124986647, 1e-12);
  for (int v = 0; v < f.depth.height; v += 37) {
    for (int u = 0; u < f.depth.width; u += 41) {
      EXPECT_EQ(f.depth.at(u, v), static_cast<std::uint16_t>(std::lround(f.trueDepth.at(u, v) / unit)));
    }
  }
  EXPECT_NEAR(f.trueDepth.at(310, 245), 0.5, 1e-4);
}

TEST(Sr300Model, NothingOutsideTheRange) {
  for (const double z : {0.15, 1.6}) {
    const Sr300Simulator sensor(test::plateScene(z), core::sr300Intrinsics(), {}, test::indoorLight());
    const RenderedFrame f = sensor.render(test::frontCamera(), 2);
    EXPECT_EQ(centreStats(f, sensor.intrinsics()).valid, 0U) << "z = " << z;
    EXPECT_EQ(f.labels.at(320, 240), 1);  // ground truth still says what is there
  }
}

TEST(Sr300Model, GrazingAnglesAndDarkSurfacesDropOut) {
  const auto validShare = [](double tilt, float albedo) {
    const Sr300Simulator sensor(test::plateScene(0.6, tilt, albedo), core::sr300Intrinsics(), {}, test::indoorLight());
    const Stats s = centreStats(sensor.render(test::frontCamera(), 3), sensor.intrinsics());
    return static_cast<double>(s.valid) / static_cast<double>(s.total);
  };
  EXPECT_GT(validShare(0.0, 0.4F), 0.99);
  EXPECT_GT(validShare(60.0, 0.4F), 0.97);  // before the grazing ramp
  const double at80 = validShare(80.0, 0.4F);
  EXPECT_GT(at80, 0.15);
  EXPECT_LT(at80, 0.65);
  EXPECT_LT(validShare(88.0, 0.4F), 0.05);
  EXPECT_LT(validShare(0.0, 0.01F), 0.55);  // dark: luminance 0.01 < 0.03
}

TEST(Sr300Model, FlyingPixelsAppearAtDepthEdges) {
  // A near plate covering the left half of the view in front of a far one.
  auto scene = std::make_shared<Scene>(*test::plateScene(1.0));
  scene->objects.push_back(
      {2, ObjectClass::Leaf, makeMaterial(Pattern::Metal, Eigen::Vector3f::Constant(0.4F), 0.F), "near"});
  Shape near = scene->shapes[0];
  near.a = Eigen::Vector3f(0.5F, 1.0F, 0.F);  // its right edge at y = 0 (the image centre column)
  near.radii = Eigen::Vector3f(1.F, 1.F, 0.F);
  near.object = 1;
  scene->shapes.push_back(near);
  const Sr300Simulator sensor(scene, core::sr300Intrinsics());
  const RenderedFrame f = sensor.render(test::frontCamera(), 4);
  int edge = 0;
  int mixed = 0;
  for (int v = 100; v < 380; ++v) {
    for (int u = 300; u < 340; ++u) {
      const float truth = f.trueDepth.at(u, v);
      const bool atEdge = (u + 1 < f.trueDepth.width && std::abs(f.trueDepth.at(u + 1, v) - truth) > 0.02F) ||
                          (u > 0 && std::abs(f.trueDepth.at(u - 1, v) - truth) > 0.02F);
      if (!atEdge || truth > 0.75F) {
        continue;  // the near side of the edge
      }
      ++edge;
      const double z = f.depth.at(u, v) * sensor.intrinsics().depthScale;
      mixed += (z > 0.55 && z < 0.95) ? 1 : 0;
    }
  }
  ASSERT_GT(edge, 200);
  const double share = static_cast<double>(mixed) / edge;
  EXPECT_NEAR(share, sensor.noise().flyingPixelProbability, 0.07) << mixed << " of " << edge;
}

TEST(Sr300Model, ColourNoiseHasTheConfiguredSigma) {
  SensorNoise noise;
  noise.exposureJitter = 0.0;
  const Sr300Simulator sensor(test::plateScene(0.5), core::sr300Intrinsics(), noise);
  const RenderedFrame f = sensor.render(test::frontCamera(), 5);
  double sum = 0;
  double sum2 = 0;
  int n = 0;
  for (int v = 200; v < 280; ++v) {
    for (int u = 280; u < 360; ++u) {
      const double c = f.color.at(u, v, 1);
      sum += c;
      sum2 += c * c;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, noise.colorSigma, 0.25);
}

TEST(Sr300Model, DeterministicAndIndependentOfThreads) {
  const Sr300Simulator sensor(test::plateScene(0.7, 30.0), core::sr300Intrinsics());
  const RenderedFrame a = sensor.render(test::frontCamera(), 9, 1);
  const RenderedFrame b = sensor.render(test::frontCamera(), 9, 2);
  const RenderedFrame c = sensor.render(test::frontCamera(), 10, 2);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_NE(a.depth, c.depth);
}

}  // namespace
}  // namespace pomeseg::sim
