/// @brief The simulated camera of a camera profile: its depth stream and how its depth fails (noise σ(z), range,
/// sunlight, edges), on top of the SR300 model's other effects.
#pragma once

#include "engine/core/camera_profile.h"
#include "engine/core/intrinsics.h"
#include "engine/sim/sr300_simulator.h"

namespace pomeseg::sim {

struct SimulatedCamera {
  core::CameraIntrinsics intrinsics;
  SensorNoise noise;
};

/// The SR300 model with the profile's resolution, focal length, depth units, range and σ(z). Technology-specific
/// failures: active stereo keeps its depth in sunlight (the sun adds texture) and its errors are spatially
/// correlated like the SR300's; time of flight loses some depth in direct sun, has more flying pixels (mixed
/// returns at edges) and a weaker ripple; a lidar indoor camera (L515) loses most of its depth in sun. The
/// calibration errors (misregistration, focal and principal point error) scale with the image size.
[[nodiscard]] SimulatedCamera simulatedCamera(const core::CameraProfile& profile);

}  // namespace pomeseg::sim
