#include "engine/sim/sr300_simulator.h"

#include "engine/core/random.h"
#include "engine/sim/materials.h"
#include "engine/sim/noise.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

namespace pomeseg::sim {
namespace {

/// Per-pixel result of the geometry pass.
struct Sample {
  float z = 0.F;  ///< noise-free depth along the optical axis (m), 0 when no hit
  float cosIncidence = 1.F;
  float luminance = 1.F;
  float sunlit = 0.F;  ///< direct sun irradiance on the surface, 0..1 (0 in shadow)
  std::uint16_t label = 0;
  std::array<float, 3> rgb{};  ///< shaded linear colour
};

float ramp(float x, float lo, float hi) {
  return std::clamp((x - lo) / (hi - lo), 0.F, 1.F);
}

template <typename Fn>
void parallelRows(int height, int threads, Fn&& fn) {
  const int workers = std::max(1, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
  if (workers == 1) {
    for (int v = 0; v < height; ++v) {
      fn(v);
    }
    return;
  }
  std::vector<std::jthread> pool;
  pool.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&, w] {
      for (int v = w; v < height; v += workers) {
        fn(v);
      }
    });
  }
}

}  // namespace

std::uint8_t linearToSrgb8(float x) {
  // A 4096-entry table: exact to the 8-bit output for the renderer's purposes, and ~20x faster
  // than std::pow per channel per pixel.
  static const std::array<std::uint8_t, 4096> table = [] {
    std::array<std::uint8_t, 4096> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double l = (static_cast<double>(i) + 0.5) / t.size();
      const double srgb = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
      t[i] = static_cast<std::uint8_t>(std::lround(srgb * 255.0));
    }
    return t;
  }();
  const float clamped = std::clamp(x, 0.F, 1.F);
  return table[std::min<std::size_t>(static_cast<std::size_t>(clamped * 4096.F), 4095)];
}

Sr300Simulator::Sr300Simulator(std::shared_ptr<const Scene> scene, core::CameraIntrinsics intrinsics, SensorNoise noise,
                               Illumination light)
    : scene_(std::move(scene)), caster_(*scene_), intrinsics_(std::move(intrinsics)), noise_(noise), light_(light) {
  // The rays of the true optics: the reported intrinsics are off by the unit's calibration error.
  core::CameraIntrinsics optics = intrinsics_;
  if (noise_.enabled) {
    optics.fx *= 1.0 + noise_.focalError;
    optics.fy *= 1.0 + noise_.focalError;
    optics.cx += noise_.principalPointErrorU;
    optics.cy += noise_.principalPointErrorV;
  }
  rays_.reserve(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  for (int v = 0; v < intrinsics_.height; ++v) {
    for (int u = 0; u < intrinsics_.width; ++u) {
      rays_.push_back(optics.ray(u, v).cast<float>().normalized());
    }
  }
}

RenderedFrame Sr300Simulator::render(const core::Pose& camera, std::uint64_t frameSeed, int threads) const {
  const int w = intrinsics_.width;
  const int h = intrinsics_.height;
  const Scene& scene = *scene_;
  std::vector<Sample> samples(static_cast<std::size_t>(w) * h);
  const Eigen::Matrix3f rotation = camera.linear().cast<float>();
  const Eigen::Vector3f origin = camera.translation().cast<float>();
  const Eigen::Vector3f sun = scene.sunDirection.normalized();
  core::Rng frameRng(frameSeed);
  const float exposure = noise_.enabled ? static_cast<float>(1.0 + frameRng.normal(0.0, noise_.exposureJitter)) : 1.F;
  // The colour camera's automatic white balance and exposure settle differently at every view.
  Eigen::Vector3f cameraGain = Eigen::Vector3f::Ones();
  if (light_.realistic) {
    core::Rng cameraRng(core::mix64(frameSeed ^ 0xC0105EEDULL));
    const float ev = static_cast<float>(std::exp(cameraRng.normal(0.0, light_.exposureSigma)));
    for (int c = 0; c < 3; ++c) {
      cameraGain[c] = ev * static_cast<float>(1.0 + cameraRng.normal(0.0, light_.whiteBalanceJitter));
    }
  }
  const Eigen::Vector3f sunLight = light_.sunColor * light_.sunIntensity;
  const Eigen::Vector3f skyLight = light_.skyColor * light_.skyIntensity;

  // Pass 1: geometry and shading, one ray per pixel centre.
  parallelRows(h, threads, [&](int v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3f& rayCam = rays_[static_cast<std::size_t>(v) * w + u];
      Ray ray;
      ray.origin = origin;
      ray.direction = rotation * rayCam;
      Sample& s = samples[static_cast<std::size_t>(v) * w + u];
      const auto hit = caster_.intersect(ray);
      if (!hit) {
        Eigen::Vector3f sky = scene.skyColor.cwiseProduct(cameraGain);
        if (light_.realistic) {
          sky = Eigen::Vector3f::Constant(luminance(sky)) +
                light_.cameraSaturation * (sky - Eigen::Vector3f::Constant(luminance(sky)));
        }
        s.rgb = {sky.x(), sky.y(), sky.z()};
        s.luminance = luminance(scene.skyColor);
        continue;
      }
      const SceneObject& object = scene.objects[hit->object];
      const Eigen::Vector3f a = albedo(object.material, hit->point, hit->local, hit->normal);
      const float diffuse = std::max(0.F, hit->normal.dot(sun));
      const float headlight = std::max(0.F, -hit->normal.dot(ray.direction));
      Eigen::Vector3f lit;
      if (!light_.realistic) {
        lit = a * (0.38F + 0.55F * diffuse + 0.22F * headlight) * exposure;
      } else {
        // Is the sun visible from here? (a shadow ray, started just off the surface)
        float sunVisible = 1.F;
        const Pattern pattern = object.material.pattern;
        const bool leaf = pattern == Pattern::Leaf;
        const float towardsSun = hit->normal.dot(sun);
        if (light_.castShadows && (towardsSun > 0.F || leaf)) {
          Ray shadow;
          shadow.origin = hit->point + hit->normal * (towardsSun > 0.F ? 2e-4F : -2e-4F);
          shadow.direction = sun;
          if (caster_.intersect(shadow)) {
            sunVisible = 0.F;
          }
        }
        const float skyView = 0.6F + 0.4F * std::max(0.F, hit->normal.z());  // more sky above than below
        lit = a.cwiseProduct(skyLight * skyView + sunLight * (std::max(0.F, towardsSun) * sunVisible));
        if (leaf && towardsSun < 0.F) {  // lit from behind: light through the blade
          lit += a.cwiseProduct(Eigen::Vector3f(1.1F, 1.25F, 0.35F)).cwiseProduct(sunLight) *
                 (light_.leafTransmission * -towardsSun * sunVisible);
        }
        const bool apple =
            pattern == Pattern::RedApple || pattern == Pattern::BicolourApple || pattern == Pattern::GreenApple;
        if (apple && towardsSun > 0.F && sunVisible > 0.F) {
          const Eigen::Vector3f half = (sun - ray.direction).normalized();
          lit += sunLight * (light_.specular * std::pow(std::max(0.F, hit->normal.dot(half)), light_.shininess));
        }
        if (leaf && sunVisible > 0.F) {  // the sheen shows on whichever side faces the sun and the camera
          const Eigen::Vector3f facing = towardsSun >= 0.F ? hit->normal : Eigen::Vector3f(-hit->normal);
          if (facing.dot(ray.direction) < 0.F) {
            const Eigen::Vector3f half = (sun - ray.direction).normalized();
            lit += sunLight * (light_.leafSheen * std::pow(std::max(0.F, facing.dot(half)), light_.leafShininess));
          }
        }
        lit = lit.cwiseProduct(cameraGain);
        const Eigen::Vector3f grey = Eigen::Vector3f::Constant(luminance(lit));
        lit = grey + light_.cameraSaturation * (lit - grey);
        s.sunlit = std::max(0.F, towardsSun) * sunVisible;
      }
      s.rgb = {lit.x(), lit.y(), lit.z()};
      s.z = hit->t * rayCam.z();
      s.cosIncidence = headlight;
      s.luminance = luminance(a);
      s.label = object.instanceId;
    }
  });

  RenderedFrame frame;
  frame.color = core::ImageRgb8(w, h, 3);
  frame.depth = core::ImageU16(w, h, 1);
  frame.labels = core::ImageU16(w, h, 1);
  frame.trueDepth = core::ImageF32(w, h, 1);
  const double unit = intrinsics_.depthScale;
  const auto depthAt = [&](int u, int v) { return samples[static_cast<std::size_t>(v) * w + u].z; };

  // Pass 2: the sensor. Every pixel draws from its own stream, so threads cannot change results.
  parallelRows(h, threads, [&](int v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Sample& s = samples[i];
      core::Rng rng(frameSeed ^ core::mix64(i));
      frame.labels.data[i] = s.label;
      frame.trueDepth.data[i] = s.z;
      // The colour pixel registered to this depth pixel sees a little beside it (misregistration).
      const int cu = noise_.enabled ? std::clamp(u + noise_.colorShiftU, 0, w - 1) : u;
      const int cv = noise_.enabled ? std::clamp(v + noise_.colorShiftV, 0, h - 1) : v;
      const Sample& seen = samples[static_cast<std::size_t>(cv) * w + cu];
      for (int c = 0; c < 3; ++c) {
        const double noisy = linearToSrgb8(seen.rgb[static_cast<std::size_t>(c)]) +
                             (noise_.enabled ? noise_.colorSigma * rng.fastNormal() : 0.0);
        frame.color.data[3 * i + static_cast<std::size_t>(c)] =
            static_cast<std::uint8_t>(std::clamp(std::lround(noisy), 0L, 255L));
      }
      if (s.z <= 0.F) {
        continue;
      }
      double z = s.z;
      if (noise_.enabled) {
        // Edges: the largest jump to a 4-neighbour (a missing neighbour counts as far background).
        float farther = s.z;
        float jump = 0.F;
        for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          if (u + du < 0 || v + dv < 0 || u + du >= w || v + dv >= h) {
            continue;
          }
          const float nz = depthAt(u + du, v + dv);
          // A neighbour with no return (nothing hit, or beyond the range) mixes only a little:
          // the far pattern is too faint to pull the depth far.
          const bool noReturn = nz <= 0.F || nz > static_cast<float>(noise_.maxRange);
          const float d = noReturn ? 10.F : nz - s.z;
          if (d > jump) {
            jump = d;
            farther = noReturn ? s.z + static_cast<float>(noise_.flyingReachOutOfRange) : nz;
          }
        }
        if (jump > noise_.edgeThreshold) {
          const double roll = rng.uniform();
          if (roll < noise_.edgeDropoutProbability) {
            continue;
          }
          if (roll < noise_.edgeDropoutProbability + noise_.flyingPixelProbability) {
            z += rng.uniform(0.15, 0.85) * (farther - s.z);  // a mixed ("flying") pixel
          }
        }
        const float incidence = std::acos(std::clamp(s.cosIncidence, 0.F, 1.F)) * 180.F / std::numbers::pi_v<float>;
        if (rng.uniform() <
            ramp(incidence, static_cast<float>(noise_.grazingStartDeg), static_cast<float>(noise_.grazingEndDeg))) {
          continue;
        }
        if (s.luminance < noise_.darkLuminance && rng.uniform() < 0.9 * (1.0 - s.luminance / noise_.darkLuminance)) {
          continue;
        }
        if (rng.uniform() < noise_.randomDropout) {
          continue;
        }
        if (s.sunlit > 0.F && rng.uniform() < noise_.sunlightDropout * s.sunlit) {
          continue;  // the sun drowns the projector's pattern
        }
        const double sigma = noise_.depthNoiseConstant + noise_.depthNoiseLinear * z + noise_.depthNoiseK * z * z;
        z += sigma * (1.0 + noise_.sunlitNoiseGain * s.sunlit) * rng.fastNormal();
        // A smooth ripple over the frame (unit σ: value noise has σ ≈ 0.2 about 0.5) and the range / incidence bias.
        const float cell = static_cast<float>(1.0 / std::max(1.0, noise_.correlationPx));
        const float ripple =
            (valueNoise(Eigen::Vector3f(u * cell, v * cell, 0.5F), static_cast<std::uint32_t>(frameSeed)) - 0.5F) /
            0.2F;
        z += noise_.correlatedNoiseRatio * sigma * ripple;
        z += (noise_.rangeBiasK + noise_.incidenceBiasK * (1.0 - std::clamp(s.cosIncidence, 0.F, 1.F))) * s.z * s.z;
      }
      if (z < noise_.minRange || z > noise_.maxRange) {
        continue;
      }
      frame.depth.data[i] = static_cast<std::uint16_t>(std::clamp(std::lround(z / unit), 1L, 65535L));
    }
  });
  return frame;
}

}  // namespace pomeseg::sim
