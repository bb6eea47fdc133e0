/// @brief Processing defaults that follow the camera: voxel sizes, supervoxel seeds, σ_n, registration distances and
/// range limits from a camera profile and the working distance.
#pragma once

#include "engine/core/camera_profile.h"
#include "engine/scan/run_config.h"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace pomeseg::scan {

/// The run configuration's defaults for `choice`: depth σ_w = σ(working distance) and the pixel footprint decide the
/// voxel (max(σ_w, 1.5 footprints), 3–8 mm), supervoxel voxel (+1 mm) and seed (5 voxels, 25–35 mm), the
/// registration's fine distances (≥ 2σ_w) and residual bound (≥ 0.8σ_w), the GPIS σ_n (≥ σ_w / 2) and the range
/// limits (the profile's near limit to working distance + 0.6 m, within the profile's far limit). The SR300 profile
/// at 0.45 m gives the RunConfig defaults unchanged. Throws core::InputError for an unknown profile or a working
/// distance outside the profile's range.
[[nodiscard]] RunConfig cameraDefaults(const CameraChoice& choice, const std::string& origin);

/// What cameraDefaults derived, for a run's report: profile, working distance, σ_w and every value it set.
[[nodiscard]] nlohmann::json cameraDefaultsReport(const CameraChoice& choice, const std::string& origin);

}  // namespace pomeseg::scan
