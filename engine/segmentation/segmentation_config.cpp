// SegmentationConfig as JSON (the "segmentation" object of a run's configuration), and the names of its settings:
// plain parsing only, apart from the sampler, so a configuration can be read (and fuzzed) without it.
#include "engine/core/error.h"
#include "engine/segmentation/segmentation.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <set>
#include <string>

namespace pomeseg::segmentation {

const char* shapeInferenceName(ShapeInference mode) {
  return mode == ShapeInference::Sampled ? "sampled" : "refit";
}

nlohmann::json segmentationConfigToJson(const SegmentationConfig& c) {
  const auto& s = c.sampler;
  const auto& m = s.model;
  const auto& b = c.baseline;
  return {{"method", c.method},
          {"observations_per_part", c.observationsPerPart},
          {"min_parts_per_object", c.minPartsPerObject},
          {"min_points_per_object", c.minPointsPerObject},
          {"min_probability", c.minProbability},
          {"min_reported_radius_m", c.minReportedRadius},
          {"max_reported_radius_m", c.maxReportedRadius},
          {"min_normal_agreement", c.minNormalAgreement},
          {"max_fit_rms_m", c.maxFitRms},
          {"surfaces", c.surfaces},
          {"free_space_margin_m", c.freeSpace.margin},
          {"max_seen_through", c.freeSpace.maxSeenThrough},
          {"frame_sigma_m", c.frameSigma},
          {"shape_free_space_pass_probability", c.shapeFreeSpace.passProbability},
          {"shape_free_space_independent_rays", c.shapeFreeSpace.independentRays},
          {"concentration", s.concentration},
          {"background_weight", s.backgroundWeight},
          {"background_sigma_factor", s.backgroundSigmaFactor},
          {"sweeps", s.sweeps},
          {"burn_in", s.burnIn},
          {"thin", s.thin},
          {"chains", s.chains},
          {"seed", s.seed},
          {"candidate_cutoff_m", s.candidateCutoff},
          {"centre_volume_m3", s.centreVolume},
          {"shape_steps", s.shapeSteps},
          {"shapes", shapeInferenceName(s.shapes)},
          {"refit_start_sweeps", s.refitStartSweeps},
          {"fruit_moves", s.fruitMoves},
          {"length_scale_m", m.lengthScale},
          {"signal_sigma_m", m.signalSigma},
          {"normal_concentration", m.normalConcentration},
          {"noise_sigma_m", m.noiseSigma},
          {"radius_prior_m", m.radiusPrior},
          {"radius_prior_sigma_m", m.radiusPriorSigma},
          {"baseline",
           {{"cluster_tolerance_m", b.clusterTolerance},
            {"min_cluster_points", b.minClusterPoints},
            {"inlier_distance_m", b.inlierDistance},
            {"min_radius_m", b.minRadius},
            {"max_radius_m", b.maxRadius},
            {"min_sphere_points", b.minSpherePoints}}}};
}

SegmentationConfig segmentationConfigFromJson(const nlohmann::json& j, const std::string& source,
                                              const SegmentationConfig& base) {
  SegmentationConfig c = base;
  if (!j.is_object()) {
    throw core::InputError(source, "field 'segmentation' must be an object");
  }
  const auto fail = [&](const std::string& key, const std::string& why) {
    throw core::InputError(source, "field 'segmentation." + key + "' " + why);
  };
  const auto number = [&](const nlohmann::json& o, const std::string& key, double lo, double hi, double& out) {
    if (const auto it = o.find(key); it != o.end()) {
      if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < lo || it->get<double>() > hi) {
        fail(key, "must be a number within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      out = it->get<double>();
    }
  };
  const auto integer = [&](const nlohmann::json& o, const std::string& key, int lo, int hi, int& out) {
    double v = out;
    number(o, key, lo, hi, v);
    if (v != std::floor(v)) {
      fail(key, "must be a whole number");
    }
    out = static_cast<int>(v);
  };
  static const std::set<std::string> known = {"method",
                                              "observations_per_part",
                                              "min_parts_per_object",
                                              "min_points_per_object",
                                              "min_probability",
                                              "surfaces",
                                              "min_reported_radius_m",
                                              "max_reported_radius_m",
                                              "min_normal_agreement",
                                              "max_fit_rms_m",
                                              "free_space_margin_m",
                                              "max_seen_through",
                                              "frame_sigma_m",
                                              "shape_free_space_pass_probability",
                                              "shape_free_space_independent_rays",
                                              "concentration",
                                              "background_weight",
                                              "background_sigma_factor",
                                              "sweeps",
                                              "burn_in",
                                              "thin",
                                              "chains",
                                              "seed",
                                              "candidate_cutoff_m",
                                              "centre_volume_m3",
                                              "shape_steps",
                                              "shapes",
                                              "refit_start_sweeps",
                                              "fruit_moves",
                                              "length_scale_m",
                                              "signal_sigma_m",
                                              "normal_concentration",
                                              "noise_sigma_m",
                                              "radius_prior_m",
                                              "radius_prior_sigma_m",
                                              "baseline"};
  for (const auto& [key, value] : j.items()) {
    if (known.count(key) == 0) {
      fail(key, "is not a known setting");
    }
  }
  if (const auto it = j.find("method"); it != j.end()) {
    if (!it->is_string() || (it->get<std::string>() != "dp-gpis" && it->get<std::string>() != "baseline")) {
      fail("method", "must be \"dp-gpis\" or \"baseline\"");
    }
    c.method = it->get<std::string>();
  }
  integer(j, "observations_per_part", 1, 32, c.observationsPerPart);
  integer(j, "min_parts_per_object", 1, 1000, c.minPartsPerObject);
  int minPoints = static_cast<int>(c.minPointsPerObject);
  integer(j, "min_points_per_object", 0, 1000000, minPoints);
  c.minPointsPerObject = static_cast<std::size_t>(minPoints);
  number(j, "min_probability", 0.0, 1.0, c.minProbability);
  number(j, "min_reported_radius_m", 0.0, 1.0, c.minReportedRadius);
  number(j, "max_reported_radius_m", 0.0, 1.0, c.maxReportedRadius);
  number(j, "min_normal_agreement", -1.0, 1.0, c.minNormalAgreement);
  number(j, "max_fit_rms_m", 0.0, 1.0, c.maxFitRms);
  number(j, "free_space_margin_m", 0.0, 1.0, c.freeSpace.margin);
  number(j, "max_seen_through", 0.0, 1.0, c.freeSpace.maxSeenThrough);
  number(j, "frame_sigma_m", 0.0, 0.1, c.frameSigma);
  number(j, "shape_free_space_pass_probability", 1e-9, 1.0, c.shapeFreeSpace.passProbability);
  number(j, "shape_free_space_independent_rays", 1.0, 1e6, c.shapeFreeSpace.independentRays);
  if (c.minReportedRadius > c.maxReportedRadius) {
    fail("min_reported_radius_m", "must not exceed max_reported_radius_m");
  }
  if (const auto it = j.find("surfaces"); it != j.end()) {
    if (!it->is_boolean()) {
      fail("surfaces", "must be true or false");
    }
    c.surfaces = it->get<bool>();
  }
  auto& s = c.sampler;
  number(j, "concentration", 1e-6, 1e6, s.concentration);
  number(j, "background_weight", 1e-6, 1e6, s.backgroundWeight);
  number(j, "background_sigma_factor", 0.1, 20.0, s.backgroundSigmaFactor);
  integer(j, "sweeps", 1, 100000, s.sweeps);
  integer(j, "burn_in", 0, 100000, s.burnIn);
  integer(j, "thin", 1, 1000, s.thin);
  integer(j, "chains", 1, 64, s.chains);
  double seed = static_cast<double>(s.seed);
  number(j, "seed", 0, 9e15, seed);
  s.seed = static_cast<std::uint64_t>(seed);
  number(j, "candidate_cutoff_m", 0.001, 1.0, s.candidateCutoff);
  number(j, "centre_volume_m3", 0.0, 1e6, s.centreVolume);
  integer(j, "shape_steps", 0, 100, s.shapeSteps);
  integer(j, "refit_start_sweeps", 0, 100000, s.refitStartSweeps);
  integer(j, "fruit_moves", 0, 100000, s.fruitMoves);
  if (const auto it = j.find("shapes"); it != j.end()) {
    if (!it->is_string() || (it->get<std::string>() != "refit" && it->get<std::string>() != "sampled")) {
      fail("shapes", "must be \"refit\" (each fruit's sphere re-fitted per sweep) or \"sampled\" (in the posterior)");
    }
    s.shapes = it->get<std::string>() == "sampled" ? ShapeInference::Sampled : ShapeInference::Refit;
  }
  number(j, "length_scale_m", 1e-4, 1.0, s.model.lengthScale);
  number(j, "signal_sigma_m", 1e-5, 1.0, s.model.signalSigma);
  number(j, "normal_concentration", 0.0, 1000.0, s.model.normalConcentration);
  number(j, "noise_sigma_m", 1e-5, 1.0, s.model.noiseSigma);
  number(j, "radius_prior_m", 0.005, 0.5, s.model.radiusPrior);
  number(j, "radius_prior_sigma_m", 1e-4, 0.5, s.model.radiusPriorSigma);
  if (s.burnIn >= s.sweeps) {
    fail("burn_in", "must be smaller than sweeps");
  }
  if (s.shapes == ShapeInference::Sampled && s.refitStartSweeps > s.burnIn) {
    fail("refit_start_sweeps", "must not exceed burn_in (the refitting sweeps are only a starting point)");
  }
  if (const auto it = j.find("baseline"); it != j.end()) {
    auto& b = c.baseline;
    number(*it, "cluster_tolerance_m", 1e-4, 1.0, b.clusterTolerance);
    integer(*it, "min_cluster_points", 3, 1000000, b.minClusterPoints);
    number(*it, "inlier_distance_m", 1e-4, 0.1, b.inlierDistance);
    number(*it, "min_radius_m", 0.001, 0.5, b.minRadius);
    number(*it, "max_radius_m", 0.001, 0.5, b.maxRadius);
    integer(*it, "min_sphere_points", 4, 1000000, b.minSpherePoints);
  }
  return c;
}

}  // namespace pomeseg::segmentation
