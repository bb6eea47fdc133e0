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
      // The blush faces the sun side and breaks into streaks at its edge; its extent varies from apple to apple.
      const float edge = 1.F - 2.F * m.blushCoverage;
      const float blush = smoothstep(edge - 0.45F, edge + 0.45F, n.dot(m.blushDirection) + 0.45F * streak);
      c = m.base + (m.blush - m.base) * blush;
      break;
    }
    default: {  // green apple
      c = m.base * (1.F + 0.25F * streak);
      break;
    }
  }
  c *= 1.F + 0.18F * mottle;
  if (m.russet > 0.F) {  // rough brown patches, mostly around the stem cavity (the apple's +z pole)
    const float patch = fractalNoise(local * 55.F, m.textureSeed + 13U) + 0.6F * dir.z();
    const float share = smoothstep(0.55F - 1.4F * m.russet, 0.7F - 1.4F * m.russet, patch);
    c += (Eigen::Vector3f(0.23F, 0.12F, 0.05F) - c) * share;
  }
  const float dots = lenticels(local, m.textureSeed);
  c += (Eigen::Vector3f(0.8F, 0.72F, 0.45F) - c) * 0.3F * dots;
  return c;
}

float srgbToLinear(float x) {
  return x <= 0.04045F ? x / 12.92F : std::pow((x + 0.055F) / 1.055F, 2.4F);
}

}  // namespace

Eigen::Vector3f albedoFromHsv(float hueDegrees, float saturation, float value) {
  const float h = std::fmod(std::fmod(hueDegrees, 360.F) + 360.F, 360.F) / 60.F;
  const float s = std::clamp(saturation, 0.F, 1.F);
  const float v = std::clamp(value, 0.F, 1.F);
  const float c = v * s;
  const float x = c * (1.F - std::abs(std::fmod(h, 2.F) - 1.F));
  Eigen::Vector3f rgb;
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {c, x, 0.F};
      break;
    case 1:
      rgb = {x, c, 0.F};
      break;
    case 2:
      rgb = {0.F, c, x};
      break;
    case 3:
      rgb = {0.F, x, c};
      break;
    case 4:
      rgb = {x, 0.F, c};
      break;
    default:
      rgb = {c, 0.F, x};
      break;
  }
  rgb.array() += v - c;
  return {srgbToLinear(rgb.x()), srgbToLinear(rgb.y()), srgbToLinear(rgb.z())};
}

namespace {

/// Matte white paper (`base`) with black squares (4 % of it: printer ink), the squares centred on the board.
Eigen::Vector3f chessboardPrint(const Material& m, const Eigen::Vector3f& local) {
  const ChessboardPrint& board = m.chessboard;
  if (board.square <= 0.F) {
    return m.base;
  }
  const float x = local.x() / board.square + 0.5F * static_cast<float>(board.squaresX);
  const float y = local.y() / board.square + 0.5F * static_cast<float>(board.squaresY);
  if (x < 0.F || y < 0.F || x >= static_cast<float>(board.squaresX) || y >= static_cast<float>(board.squaresY)) {
    return m.base;
  }
  const bool black = (static_cast<int>(x) + static_cast<int>(y)) % 2 == 0;
  return black ? Eigen::Vector3f(m.base * 0.04F) : m.base;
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
    case Pattern::Chessboard:
      c = chessboardPrint(m, local);
      break;
  }
  return c.cwiseMax(0.F).cwiseMin(1.F);
}

}  // namespace pomeseg::sim
