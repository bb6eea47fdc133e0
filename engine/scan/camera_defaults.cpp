#include "engine/scan/camera_defaults.h"

#include "engine/core/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pomeseg::scan {
namespace {

constexpr double kSmoothingFromSigma = 0.004;  ///< m: depth noise from which each view's depth is smoothed

double distanceOf(const CameraChoice& choice, const core::CameraProfile& p, const std::string& origin) {
  const double z = choice.workingDistance > 0.0 ? choice.workingDistance : p.typicalRange;
  if (!std::isfinite(z) || z < p.minRange || z > p.maxRange) {
    throw core::InputError(origin, "working distance " + std::to_string(z) + " m is outside the " + p.name +
                                       "'s range (" + std::to_string(p.minRange) + "–" + std::to_string(p.maxRange) +
                                       " m)");
  }
  return z;
}

}  // namespace

RunConfig cameraDefaults(const CameraChoice& choice, const std::string& origin) {
  RunConfig c;
  if (choice.profile.empty()) {
    return c;
  }
  const core::CameraProfile p = core::cameraProfile(choice.profile, origin);
  const double z = distanceOf(choice, p, origin);
  if (p.name == "sr300" && std::abs(z - p.typicalRange) < 1e-9) {
    return c;  // the defaults were chosen for it
  }
  const double sigma = p.depthSigma(z);
  auto& pipe = c.pipeline;
  const double voxel = std::clamp(std::max(sigma, 1.5 * p.pixelFootprint(z)), 0.003, 0.008);
  pipe.viewVoxel = voxel;
  pipe.mapVoxel = voxel;
  // Edge-preserving smoothing of each view's depth, as RealSense's spatial filter, for noise of 4 mm and more. Chosen
  // on tuning seeds 1-6 (docs/hardware.md): on the D435 at 1.4 m (σ 7 mm) it lifts F1 from 0.43 to 0.75 and takes
  // the diameter bias from −5.7 to −1.8 mm (2σ to 5σ give the same); on the Azure Kinect (σ 2.7 mm) it merges
  // touching apples (trellis-dense F1 0.81 → 0.66), so it stays off there.
  if (sigma >= kSmoothingFromSigma) {
    pipe.depthSmoothing.rangeSigma = 3.0 * sigma;
  }
  pipe.rangeMin = std::max(p.minRange, 0.2);
  pipe.rangeMax = std::min(p.maxRange, z + 0.6);
  pipe.supervoxels.voxelResolution = voxel + 0.001;
  pipe.supervoxels.seedResolution = std::clamp(5.0 * voxel, 0.025, 0.035);
  auto& reg = pipe.registration;
  reg.voxel = std::max(reg.voxel, voxel);
  for (double& d : reg.distances) {
    d = std::max(d, 2.0 * sigma);
  }
  std::sort(reg.distances.begin(), reg.distances.end(), std::greater<>());
  reg.maxRmsResidual = std::max(reg.maxRmsResidual, 0.8 * sigma);
  auto& model = c.segmentation.sampler.model;
  model.noiseSigma = std::max(model.noiseSigma, 0.5 * sigma);
  // The shape check's RMS bound holds sphere-fit residuals; with noisier depth they grow with σ_w.
  c.segmentation.maxFitRms = std::max(c.segmentation.maxFitRms, sigma);
  // Every value derived here must be one the configuration's readers accept, so that the document a run writes reads
  // back (found by run_config_fuzzer: the D435 at 5.2 m derived a smoothing range of 0.30 m, beyond its 0.2 m).
  const std::string derived = origin + ": the " + p.name + " at " + std::to_string(std::lround(z * 100.0)) +
                              " cm (depth noise " + std::to_string(std::lround(sigma * 1000.0)) +
                              " mm) is too far for the pipeline";
  (void)perception::pipelineConfigFromJson(perception::pipelineConfigToJson(c.pipeline), derived, c.pipeline);
  (void)segmentation::segmentationConfigFromJson(segmentation::segmentationConfigToJson(c.segmentation), derived,
                                                 c.segmentation);
  return c;
}

nlohmann::json cameraDefaultsReport(const CameraChoice& choice, const std::string& origin) {
  if (choice.profile.empty()) {
    return nullptr;
  }
  const core::CameraProfile p = core::cameraProfile(choice.profile, origin);
  const double z = distanceOf(choice, p, origin);
  const RunConfig c = cameraDefaults(choice, origin);
  return {{"profile", p.name},
          {"description", p.description},
          {"working_distance_m", z},
          {"working_distance_from", choice.workingDistance > 0.0 ? "configuration" : "the profile's typical range"},
          {"depth_sigma_m", p.depthSigma(z)},
          {"noise_source", p.noiseSource},
          {"derived",
           {{"view_voxel", c.pipeline.viewVoxel},
            {"map_voxel", c.pipeline.mapVoxel},
            {"depth_smoothing_range_m", c.pipeline.depthSmoothing.rangeSigma},
            {"range_min", c.pipeline.rangeMin},
            {"range_max", c.pipeline.rangeMax},
            {"supervoxel_voxel_resolution", c.pipeline.supervoxels.voxelResolution},
            {"supervoxel_seed_resolution", c.pipeline.supervoxels.seedResolution},
            {"registration_distances", c.pipeline.registration.distances},
            {"registration_max_rms_residual", c.pipeline.registration.maxRmsResidual},
            {"gpis_noise_sigma", c.segmentation.sampler.model.noiseSigma},
            {"max_fit_rms", c.segmentation.maxFitRms}}},
          {"note", "explicit values in the configuration override these"}};
}

}  // namespace pomeseg::scan
