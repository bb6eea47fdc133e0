/// @brief CameraProfile: what an RGB-D camera model measures — depth stream, working range and depth noise σ(z),
/// each with its published source — for the simulator and the processing defaults.
#pragma once

#include "engine/core/intrinsics.h"

#include <optional>
#include <string>
#include <vector>

namespace pomeseg::core {

/// How depth is measured; it decides how the camera fails (sunlight, edges, dark surfaces).
enum class DepthTechnology { StructuredLight, ActiveStereo, TimeOfFlight, Lidar };

/// One camera model's depth stream. Threading: a plain value.
struct CameraProfile {
  std::string name;         ///< "sr300", "d435", …
  std::string description;  ///< "Intel RealSense D435 (active stereo, 848×480 depth)"
  DepthTechnology technology = DepthTechnology::ActiveStereo;
  CameraIntrinsics depth;      ///< the depth stream the profile uses (resolution, focal length, depth units)
  double minRange = 0.2;       ///< m: nearer surfaces give no depth
  double maxRange = 1.5;       ///< m: farther surfaces give no depth
  double typicalRange = 0.45;  ///< m: the working distance the processing defaults assume when none is given
  /// Depth noise (1σ, metres) at range z: σ(z) = noiseConstant + noiseLinear·z + noiseQuadratic·z².
  double noiseConstant = 0.0;
  double noiseLinear = 0.0;
  double noiseQuadratic = 0.006;
  std::string noiseSource;      ///< where σ(z) comes from (datasheet, paper, measurement)
  bool worksInSunlight = true;  ///< false: its active illumination is washed out outdoors (SR300, L515)

  [[nodiscard]] double depthSigma(double z) const { return noiseConstant + noiseLinear * z + noiseQuadratic * z * z; }
  /// The footprint of one depth pixel at range z (m).
  [[nodiscard]] double pixelFootprint(double z) const { return z / depth.fx; }
};

/// Every profile: sr300, d415, d435, l515, azure-kinect-nfov, azure-kinect-1080p, azure-kinect-wfov,
/// generic.
[[nodiscard]] const std::vector<CameraProfile>& cameraProfiles();
[[nodiscard]] std::vector<std::string> cameraProfileNames();
/// nullopt for an unknown name.
[[nodiscard]] std::optional<CameraProfile> findCameraProfile(const std::string& name);
/// The profile, or core::InputError naming `origin` and listing the known names.
[[nodiscard]] CameraProfile cameraProfile(const std::string& name, const std::string& origin);

}  // namespace pomeseg::core
