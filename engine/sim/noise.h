/// @brief Hash-based value noise for procedural textures (deterministic, thread-free, no tables).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

namespace pomeseg::sim {

/// Uniform [0, 1) from integer lattice coordinates and a seed.
[[nodiscard]] inline float latticeHash(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  std::uint32_t h = seed * 0x9E3779B1U;
  h ^= static_cast<std::uint32_t>(x) * 0x85EBCA77U;
  h = (h << 13U) | (h >> 19U);
  h ^= static_cast<std::uint32_t>(y) * 0xC2B2AE3DU;
  h = (h << 13U) | (h >> 19U);
  h ^= static_cast<std::uint32_t>(z) * 0x27D4EB2FU;
  h ^= h >> 15U;
  h *= 0x2C1B3C6DU;
  h ^= h >> 12U;
  h *= 0x297A2D39U;
  h ^= h >> 15U;
  return static_cast<float>(h >> 8U) * (1.0F / 16777216.0F);
}

/// Smooth value noise in [0, 1) at point p (lattice spacing 1).
[[nodiscard]] inline float valueNoise(const Eigen::Vector3f& p, std::uint32_t seed) {
  const float fx = std::floor(p.x());
  const float fy = std::floor(p.y());
  const float fz = std::floor(p.z());
  const auto ix = static_cast<std::int32_t>(fx);
  const auto iy = static_cast<std::int32_t>(fy);
  const auto iz = static_cast<std::int32_t>(fz);
  const auto fade = [](float t) { return t * t * (3.F - 2.F * t); };
  const float u = fade(p.x() - fx);
  const float v = fade(p.y() - fy);
  const float w = fade(p.z() - fz);
  const auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const auto h = [&](int dx, int dy, int dz) { return latticeHash(ix + dx, iy + dy, iz + dz, seed); };
  return lerp(lerp(lerp(h(0, 0, 0), h(1, 0, 0), u), lerp(h(0, 1, 0), h(1, 1, 0), u), v),
              lerp(lerp(h(0, 0, 1), h(1, 0, 1), u), lerp(h(0, 1, 1), h(1, 1, 1), u), v), w);
}

/// Two octaves of value noise, centred on 0 (about -0.5..0.5).
[[nodiscard]] inline float fractalNoise(const Eigen::Vector3f& p, std::uint32_t seed) {
  return 0.65F * valueNoise(p, seed) + 0.35F * valueNoise(2.1F * p, seed + 17U) - 0.5F;
}

}  // namespace pomeseg::sim
