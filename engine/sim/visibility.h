/// @brief Apple visibility: the share of each apple's surface seen in at least one frame of a session.
#pragma once

#include "engine/core/intrinsics.h"
#include "engine/core/pose.h"
#include "engine/sim/ray_caster.h"
#include "engine/sim/scene.h"

#include <vector>

namespace pomeseg::sim {

/// For every apple of the caster's scene, the fraction of `samplesPerApple` evenly spread surface
/// points that at least one camera sees: inside the image, facing the camera, within the sensor's
/// range, and not occluded (a ray from the camera reaches the point on that apple).
[[nodiscard]] std::vector<double> appleVisibleFractions(const RayCaster& caster,
                                                        const core::CameraIntrinsics& intrinsics,
                                                        const std::vector<core::Pose>& cameras, double minRange,
                                                        double maxRange, int samplesPerApple = 600);

}  // namespace pomeseg::sim
