#include "engine/sim/materials.h"

#include "engine/sim/noise.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::sim {
namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.F, 1.F);
  return t * t * (3.F - 2.F * t);
}

/// Small bright dots (lenticels) on apple skin.
float lenticels(const Eigen::Vector3f& local, std::uint32_t seed) {
  const float n = valueNoise(local * 450.F, seed + 101U);
  return smoothstep(0.84F, 0.92F, n);
}

Eigen::Vector3f appleSkin(const Material& m, const Eigen::Vector3f& local, const Eigen::Vector3f& n) {
  const Eigen::Vector3f dir = local.normalized();
  // Streaks run from stem to calyx: noise stretched along the apple's axis (local z).
  const Eigen::Vector3f streakCoord(dir.x() * 14.F, dir.y() * 14.F, dir.z() * 2.5F);
  const float streak = fractalNoise(streakCoord, m.textureSeed);
  const float mottle = fractalNoise(local * 90.F, m.textureSeed + 7U);
  Eigen::Vector3f c = m.base;
  switch (m.pattern) {
    case Pattern::RedApple: {
      const Eigen::Vector3f darkRed(0.42F, 0.03F, 0.04F);
      c = m.base + (darkRed - m.base) * std::clamp(0.5F + 1.6F * streak, 0.F, 1.F) * 0.6F;
      break;
    }
    case Pattern::BicolourApple: {
      const Eigen::Vector3f red(0.62F, 0.07F, 0.05F);
      const float blush = smoothstep(-0.35F, 0.55F, n.dot(m.blushDirection) + 0.45F * streak);
      c = m.base + (red - m.base) * blush;
      break;
    }
    default: {  // green apple
      c = m.base * (1.F + 0.25F * streak);
      break;
    }
  }
  c *= 1.F + 0.18F * mottle;
  const float dots = lenticels(local, m.textureSeed);
  c += (Eigen::Vector3f(0.8F, 0.72F, 0.45F) - c) * 0.3F * dots;
  return c;
}

}  // namespace

Eigen::Vector3f albedo(const Material& m, const Eigen::Vector3f& p, const Eigen::Vector3f& local,
                       const Eigen::Vector3f& n) {
  Eigen::Vector3f c = m.base;
  switch (m.pattern) {
    case Pattern::RedApple:
    case Pattern::BicolourApple:
    case Pattern::GreenApple:
      c = appleSkin(m, local, n);
      break;
    case Pattern::Leaf: {
      // Veins: a darker midrib along the leaf's long axis and gentle mottling.
      const float midrib = 1.F - smoothstep(0.0F, 0.0025F, std::abs(local.y()));
      c = m.base * (1.F + 0.22F * fractalNoise(local * 120.F, m.textureSeed)) +
          Eigen::Vector3f(0.06F, 0.08F, 0.02F) * midrib;
      break;
    }
    case Pattern::Bark:
      c = m.base *
          (1.F + 0.45F * fractalNoise(Eigen::Vector3f(p.x() * 60.F, p.y() * 60.F, p.z() * 15.F), m.textureSeed));
      break;
    case Pattern::Wood:
      c = m.base * (1.F + 0.3F * fractalNoise(Eigen::Vector3f(p.x() * 40.F, p.y() * 40.F, p.z() * 4.F), m.textureSeed));
      break;
    case Pattern::Metal:
      c = m.base;
      break;
    case Pattern::Ground:
      c = m.base * (1.F + 0.6F * fractalNoise(p * 25.F, m.textureSeed));
      break;
    case Pattern::Wall:
      c = m.base * (1.F + 0.1F * fractalNoise(p * 3.F, m.textureSeed));
      break;
  }
  return c.cwiseMax(0.F).cwiseMin(1.F);
}

}  // namespace pomeseg::sim
