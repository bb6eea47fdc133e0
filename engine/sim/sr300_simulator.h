/// @brief Sr300Simulator: renders aligned colour, depth (SR300 units) and instance labels with a sensor noise model.
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/pose.h"
#include "engine/sim/ray_caster.h"
#include "engine/sim/scene.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace pomeseg::sim {

/// The noise model. Defaults follow the SR300 figures of docs/hardware.md and are documented in
/// docs/simulator.md; `enabled = false` renders ideal data (tests, ground truth).
struct SensorNoise {
  bool enabled = true;
  double depthNoiseK = 0.006;            ///< σ_z = k·z² (1/m): 0.54 mm at 0.3 m, 1.5 mm at 0.5 m, 6 mm at 1 m ...
  double depthNoiseConstant = 0.0;       ///< ... + this (m) ...
  double depthNoiseLinear = 0.0;         ///< ... + this·z: time-of-flight and lidar noise grows about linearly
  double minRange = 0.2;                 ///< m: nearer surfaces give no depth
  double maxRange = 1.5;                 ///< m: farther surfaces give no depth
  double edgeThreshold = 0.02;           ///< m: depth jump to a 4-neighbour that makes a pixel an edge pixel
  double flyingPixelProbability = 0.2;   ///< edge pixels whose depth mixes fore- and background
  double edgeDropoutProbability = 0.25;  ///< edge pixels that lose their depth
  double flyingReachOutOfRange = 0.08;   ///< m a flying pixel can trail towards out-of-range background
  double grazingStartDeg = 70.0;         ///< incidence where dropouts start ...
  double grazingEndDeg = 86.0;           ///< ... and where every pixel drops out
  double darkLuminance = 0.03;           ///< albedo luminance below which depth starts to drop out
  double randomDropout = 0.002;          ///< everywhere
  double colorSigma = 2.5;               ///< 8-bit units, per channel
  double exposureJitter = 0.03;          ///< relative, per frame (with the simple light; Illumination has its own)
  /// Sunlight washes out the SR300's infrared pattern (it is an indoor camera): in direct sun, depth drops out with
  /// this probability at full irradiance, and the remaining depth is noisier by sunlitNoiseGain.
  double sunlightDropout = 0.15;
  double sunlitNoiseGain = 1.5;
  // Structured light's errors are not independent per pixel (docs/simulator.md, "SR300 model"):
  double correlatedNoiseRatio = 0.5;  ///< a smooth per-frame depth ripple, σ = ratio × k·z² ...
  double correlationPx = 24.0;        ///< ... correlated over this many pixels
  double rangeBiasK = 0.002;          ///< depth reads long by rangeBiasK·z² (m⁻¹): 0.5 mm at 0.5 m, 2 mm at 1 m
  double incidenceBiasK = 0.01;       ///< and longer still on oblique surfaces: incidenceBiasK·z²·(1 − cos θ)
  // Calibration of this unit (fixed, not random): the colour camera sits off its calibrated registration, and the
  // true optics differ from the intrinsics the camera reports. Frames carry the reported intrinsics.
  int colorShiftU = 1;  ///< colour-to-depth misregistration, pixels
  int colorShiftV = -1;
  double focalError = 0.008;          ///< true focal length = reported × (1 + focalError)
  double principalPointErrorU = 1.5;  ///< px
  double principalPointErrorV = -1.0;
};

/// The light of an orchard and the colour camera's automatic white balance and exposure: what makes a fixed colour
/// threshold keep some leaves and lose some apple skin. Each figure is modelled on a real one (docs/simulator.md,
/// "Light"); `realistic = false` renders the old white, shadowless light (ideal data for tests).
struct Illumination {
  bool realistic = true;
  Eigen::Vector3f sunColor{1.00F, 0.92F, 0.80F};  ///< linear, relative: direct sun ≈ 5000 K against a ≈ 10000 K sky
  float sunIntensity = 1.1F;
  Eigen::Vector3f skyColor{0.52F, 0.66F, 0.95F};  ///< the sky's ambient light: bluish (shadows turn cool)
  float skyIntensity = 0.40F;                     ///< a shadowed patch gets about a third of the sunlit light
  bool castShadows = true;                        ///< shadow rays towards the sun
  float specular = 0.30F;                         ///< apple skin's waxy cuticle: Blinn-Phong strength ...
  float shininess = 60.F;                         ///< ... and exponent (small, bright, white highlights)
  float leafTransmission = 0.35F;                 ///< a leaf lit from behind glows yellow-green (backlit leaves)
  float leafSheen = 0.12F;                        ///< leaves' waxy upper side: a broad, white sheen ...
  float leafShininess = 8.F;                      ///< ... (a low Blinn-Phong exponent)
  /// The colour camera's rendition: chroma kept after its colour processing (1 = none lost). Calibrated so that
  /// simulated foliage has the saturation of real RGB-D camera images of orchards (docs/simulator.md, "Colours").
  float cameraSaturation = 0.6F;
  float whiteBalanceJitter = 0.05F;  ///< per view, per channel gain σ (auto white balance hunting between views)
  float exposureSigma = 0.22F;       ///< per view, σ of log exposure (auto exposure over- and under-shooting)
};

/// One rendered frame. `depth` is in raw units of `intrinsics.depthScale` (0 = no depth);
/// `labels` holds instance ids (0 = no object hit); `trueDepth` is the noise-free z in metres
/// (0 where no surface), kept for evaluation.
struct RenderedFrame {
  core::ImageRgb8 color;
  core::ImageU16 depth;
  core::ImageU16 labels;
  core::ImageF32 trueDepth;
};

/// Threading: render() is const and may run concurrently; it uses `threads` worker threads itself
/// (0 = all cores). Results do not depend on the thread count.
class Sr300Simulator {
 public:
  Sr300Simulator(std::shared_ptr<const Scene> scene, core::CameraIntrinsics intrinsics, SensorNoise noise = {},
                 Illumination light = {});

  /// Renders from the camera optical frame `camera` (in base). `frameSeed` drives every random draw.
  [[nodiscard]] RenderedFrame render(const core::Pose& camera, std::uint64_t frameSeed, int threads = 0) const;

  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const SensorNoise& noise() const { return noise_; }
  [[nodiscard]] const Illumination& light() const { return light_; }
  [[nodiscard]] const RayCaster& caster() const { return caster_; }
  [[nodiscard]] const std::shared_ptr<const Scene>& scene() const { return scene_; }

 private:
  std::shared_ptr<const Scene> scene_;
  RayCaster caster_;
  core::CameraIntrinsics intrinsics_;
  SensorNoise noise_;
  Illumination light_;
  std::vector<Eigen::Vector3f> rays_;  ///< unit ray per pixel in the camera frame
};

/// linear 0..1 -> sRGB 8-bit.
[[nodiscard]] std::uint8_t linearToSrgb8(float linear);

}  // namespace pomeseg::sim
