#include "engine/sim/camera_simulation.h"

#include <cmath>

namespace pomeseg::sim {

SimulatedCamera simulatedCamera(const core::CameraProfile& profile) {
  SimulatedCamera c;
  c.intrinsics = profile.depth;
  SensorNoise& n = c.noise;  // the SR300's defaults, then the profile's
  if (profile.name == "sr300") {
    return c;
  }
  n.depthNoiseK = profile.noiseQuadratic;
  n.depthNoiseConstant = profile.noiseConstant;
  n.depthNoiseLinear = profile.noiseLinear;
  n.minRange = profile.minRange;
  n.maxRange = profile.maxRange;
  // Depth biases scale like the noise: the SR300's bias is a third of its σ at any range.
  const double quadraticShare = profile.noiseQuadratic > 0.0 ? 1.0 : 0.0;
  n.rangeBiasK = quadraticShare * profile.noiseQuadratic / 3.0;
  n.incidenceBiasK = quadraticShare * profile.noiseQuadratic * 1.5;
  switch (profile.technology) {
    case core::DepthTechnology::ActiveStereo:
      n.sunlightDropout = 0.0;
      n.sunlitNoiseGain = 0.3;  // the projector is washed out; passive stereo in sunlight is slightly noisier
      break;
    case core::DepthTechnology::TimeOfFlight:
      n.sunlightDropout = 0.25;
      n.sunlitNoiseGain = 1.0;
      n.flyingPixelProbability = 0.35;
      n.correlatedNoiseRatio = 0.25;
      break;
    case core::DepthTechnology::Lidar:
      n.sunlightDropout = 0.6;
      n.sunlitNoiseGain = 2.0;
      n.correlatedNoiseRatio = 0.1;
      break;
    case core::DepthTechnology::StructuredLight:
      n.sunlightDropout = profile.worksInSunlight ? 0.0 : n.sunlightDropout;
      break;
  }
  // Ripple correlation and calibration errors in pixels follow the image size (they were set for 640 px).
  const double scale = profile.depth.width / 640.0;
  n.correlationPx *= scale;
  n.colorShiftU = static_cast<int>(std::lround(n.colorShiftU * scale));
  n.colorShiftV = static_cast<int>(std::lround(n.colorShiftV * scale));
  n.principalPointErrorU *= scale;
  n.principalPointErrorV *= scale;
  return c;
}

}  // namespace pomeseg::sim
