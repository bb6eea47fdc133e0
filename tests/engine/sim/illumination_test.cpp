// The orchard's light and the colour camera's pipeline, measured on rendered frames: cast shadows are darker and
// cooler within a stated hue band, apple skin has specular highlights, backlit leaves glow, white balance and
// exposure drift between views by their stated sigmas, and sunlight washes out the SR300's depth.
#include "engine/sim/sr300_simulator.h"
#include "tests/engine/sim/sim_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace pomeseg::sim {
namespace {

struct Hsv {
  double h = 0.0;  ///< degrees
  double s = 0.0;
  double v = 0.0;  ///< 0..1
};

Hsv hsvOf(double r, double g, double b) {
  const double mx = std::max({r, g, b});
  const double mn = std::min({r, g, b});
  Hsv out;
  out.v = mx / 255.0;
  out.s = mx > 0.0 ? (mx - mn) / mx : 0.0;
  if (mx - mn < 1e-9) {
    return out;
  }
  if (mx == r) {
    out.h = 60.0 * std::fmod((g - b) / (mx - mn), 6.0);
  } else if (mx == g) {
    out.h = 60.0 * ((b - r) / (mx - mn) + 2.0);
  } else {
    out.h = 60.0 * ((r - g) / (mx - mn) + 4.0);
  }
  return out.h < 0.0 ? Hsv{out.h + 360.0, out.s, out.v} : out;
}

/// The mean colour of a square patch of the image, as HSV.
Hsv patch(const core::ImageRgb8& image, int cu, int cv, int half = 6) {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  int n = 0;
  for (int v = cv - half; v <= cv + half; ++v) {
    for (int u = cu - half; u <= cu + half; ++u) {
      r += image.at(u, v, 0);
      g += image.at(u, v, 1);
      b += image.at(u, v, 2);
      ++n;
    }
  }
  return hsvOf(r / n, g / n, b / n);
}

void addSphere(Scene& scene, const Eigen::Vector3f& centre, float radius, Pattern pattern,
               const Eigen::Vector3f& albedo, std::uint16_t id) {
  scene.objects.push_back({id, ObjectClass::Apple, makeMaterial(pattern, albedo, 0.F), "sphere"});
  Shape s;
  s.kind = ShapeKind::Ellipsoid;
  s.a = centre;
  s.radii = Eigen::Vector3f::Constant(radius);
  s.object = static_cast<std::uint32_t>(scene.objects.size() - 1);
  scene.shapes.push_back(s);
}

double hueDistance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 360.0 - d);
}

TEST(Illumination, ACastShadowIsDarkerAndCoolerWithinAStatedHueBand) {
  // A leaf-green plate 1 m ahead, the sun up and behind the camera; a ball 20 cm in front of the plate, above the
  // line of sight, shadows the plate's centre.
  auto scene = std::make_shared<Scene>(*test::plateScene(1.0, 0.0, 0.2F));
  scene->objects[0].material = makeMaterial(Pattern::Metal, Eigen::Vector3f(0.09F, 0.22F, 0.05F), 0.F);
  scene->sunDirection = Eigen::Vector3f(-1.F, 0.F, 1.F).normalized();
  addSphere(*scene, Eigen::Vector3f(0.8F, 0.F, 0.2F), 0.06F, Pattern::Metal, Eigen::Vector3f::Constant(0.3F), 2);
  SensorNoise quiet;
  quiet.colorSigma = 0.0;
  const Sr300Simulator sensor(scene, core::sr300Intrinsics(), quiet);
  const RenderedFrame f = sensor.render(test::frontCamera(), 5);
  const Hsv shadow = patch(f.color, 310, 245);  // the plate's centre, in the ball's shadow
  const Hsv lit = patch(f.color, 420, 245);     // 24 cm to the side, in the sun
  std::cout << "[ measured ] shadow V " << shadow.v << " vs sunlit " << lit.v << " (ratio " << shadow.v / lit.v
            << "), hue " << shadow.h << " vs " << lit.h << " deg, S " << shadow.s << " vs " << lit.s << "\n";
  EXPECT_LT(shadow.v, 0.65 * lit.v) << "the shadow takes the direct sun away";
  EXPECT_GT(shadow.v, 0.2 * lit.v) << "the sky still lights it";
  EXPECT_LT(hueDistance(shadow.h, lit.h), 25.0) << "a leaf in shadow is still green (the band: 25 degrees)";
  EXPECT_GT(shadow.h, lit.h) << "the blue sky cools it (green moves towards cyan)";
  // Without the realistic light there is no shadow at all.
  const Sr300Simulator simple(scene, core::sr300Intrinsics(), quiet, test::indoorLight());
  const RenderedFrame g = simple.render(test::frontCamera(), 5);
  EXPECT_NEAR(patch(g.color, 310, 245).v, patch(g.color, 420, 245).v, 0.03);
}

TEST(Illumination, AppleSkinHasSpecularHighlights) {
  // Two red balls side by side, the sun behind the camera: the apple's waxy skin shows a white highlight where the
  // surface mirrors the sun; a matte ball of the same colour does not.
  auto scene = std::make_shared<Scene>();
  scene->sunDirection = Eigen::Vector3f(-1.F, 0.F, 0.15F).normalized();
  addSphere(*scene, Eigen::Vector3f(0.5F, 0.06F, 0.F), 0.04F, Pattern::RedApple, Eigen::Vector3f(0.5F, 0.05F, 0.04F),
            1);
  addSphere(*scene, Eigen::Vector3f(0.5F, -0.06F, 0.F), 0.04F, Pattern::Metal, Eigen::Vector3f(0.5F, 0.05F, 0.04F), 2);
  SensorNoise quiet;
  quiet.colorSigma = 0.0;
  Illumination light;
  light.exposureSigma = 0.F;
  light.whiteBalanceJitter = 0.F;
  quiet.colorShiftU = 0;  // misregistered colour would put bright sky on the balls' rims
  quiet.colorShiftV = 0;
  const Sr300Simulator sensor(scene, core::sr300Intrinsics(), quiet, light);
  const RenderedFrame f = sensor.render(test::frontCamera(), 3);
  const auto highlightPixels = [&](std::uint16_t label) {
    int n = 0;
    for (std::size_t i = 0; i < f.labels.data.size(); ++i) {
      if (f.labels.data[i] == label) {
        const Hsv c = hsvOf(f.color.data[3 * i], f.color.data[3 * i + 1], f.color.data[3 * i + 2]);
        n += c.v > 0.85 && c.s < 0.45 ? 1 : 0;  // bright and washed out: no longer "red"
      }
    }
    return n;
  };
  std::cout << "[ measured ] highlight pixels: apple " << highlightPixels(1) << ", matte " << highlightPixels(2)
            << "\n";
  EXPECT_GT(highlightPixels(1), 15);
  EXPECT_EQ(highlightPixels(2), 0);
}

TEST(Illumination, ALeafLitFromBehindGlowsYellowGreen) {
  auto scene = std::make_shared<Scene>(*test::plateScene(0.6, 0.0, 0.2F));
  scene->objects[0].material = makeMaterial(Pattern::Leaf, Eigen::Vector3f(0.08F, 0.2F, 0.05F), 0.F);
  scene->sunDirection = Eigen::Vector3f(1.F, 0.F, 0.4F).normalized();  // the sun beyond the leaf
  SensorNoise quiet;
  quiet.colorSigma = 0.0;
  Illumination light;
  light.exposureSigma = 0.F;
  light.whiteBalanceJitter = 0.F;
  Illumination opaque = light;
  opaque.leafTransmission = 0.F;
  const Hsv through = patch(
      Sr300Simulator(scene, core::sr300Intrinsics(), quiet, light).render(test::frontCamera(), 1).color, 320, 240);
  const Hsv dark = patch(
      Sr300Simulator(scene, core::sr300Intrinsics(), quiet, opaque).render(test::frontCamera(), 1).color, 320, 240);
  std::cout << "[ measured ] backlit leaf V " << through.v << " (opaque " << dark.v << "), hue " << through.h << " ("
            << dark.h << ")\n";
  EXPECT_GT(through.v, 1.3 * dark.v);
  EXPECT_LT(through.h, dark.h) << "towards yellow";
}

TEST(Illumination, WhiteBalanceAndExposureDriftBetweenViewsByTheirSigmas) {
  const auto scene = test::plateScene(0.6, 0.0, 0.18F);
  SensorNoise quiet;
  quiet.colorSigma = 0.0;
  const Illumination light;
  const Sr300Simulator sensor(scene, core::sr300Intrinsics(), quiet, light);
  const Sr300Simulator simple(scene, core::sr300Intrinsics(), quiet, test::indoorLight());
  const auto spread = [](const std::vector<double>& v) {
    double m = 0.0;
    for (const double x : v) {
      m += x;
    }
    m /= static_cast<double>(v.size());
    double s = 0.0;
    for (const double x : v) {
      s += (x - m) * (x - m);
    }
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  std::vector<double> redGreen, brightness, simpleRedGreen;
  for (std::uint64_t view = 0; view < 24; ++view) {
    const RenderedFrame f = sensor.render(test::frontCamera(), 100 + view);
    const double r = f.color.at(320, 240, 0);
    const double g = f.color.at(320, 240, 1);
    redGreen.push_back(std::log(r / g));
    brightness.push_back(std::log(g));
    const RenderedFrame s = simple.render(test::frontCamera(), 100 + view);
    simpleRedGreen.push_back(std::log(static_cast<double>(s.color.at(320, 240, 0)) / s.color.at(320, 240, 1)));
  }
  std::cout << "[ measured ] per view: log R/G sigma " << spread(redGreen) << ", log brightness sigma "
            << spread(brightness) << "\n";
  // Two independent channel gains of sigma 0.05 make log(R/G) spread by about 0.07 (through sRGB: ~0.03).
  EXPECT_GT(spread(redGreen), 0.015);
  EXPECT_LT(spread(redGreen), 0.12);
  EXPECT_GT(spread(brightness), 0.05) << "exposure hunts between views";
  EXPECT_LT(spread(simpleRedGreen), 0.01) << "the simple light keeps the colour";
}

TEST(Illumination, SunlightWashesOutTheSr300sDepth) {
  const auto validShare = [](const Eigen::Vector3f& sun) {
    auto scene = std::make_shared<Scene>(*test::plateScene(0.6));
    scene->sunDirection = sun;
    const Sr300Simulator sensor(scene, core::sr300Intrinsics());
    const RenderedFrame f = sensor.render(test::frontCamera(), 9);
    std::size_t valid = 0;
    std::size_t total = 0;
    for (int v = 160; v < 320; ++v) {
      for (int u = 220; u < 420; ++u) {
        ++total;
        valid += f.depth.at(u, v) != 0 ? 1 : 0;
      }
    }
    return static_cast<double>(valid) / static_cast<double>(total);
  };
  const SensorNoise defaults;
  const double frontal = validShare(Eigen::Vector3f(-1.F, 0.F, 0.F));  // full sun on the plate
  const double behind = validShare(Eigen::Vector3f(1.F, 0.F, 0.F));    // the plate's own shadow
  std::cout << "[ measured ] valid depth: " << frontal << " in full sun, " << behind << " in shade\n";
  EXPECT_NEAR(frontal, 1.0 - defaults.sunlightDropout, 0.02);
  EXPECT_GT(behind, 0.99);
}

}  // namespace
}  // namespace pomeseg::sim
