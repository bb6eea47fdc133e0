#include "engine/segmentation/segmentation.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"
#include "engine/segmentation/free_space_map.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

namespace pomeseg::segmentation {
namespace {

void writeJson(const std::filesystem::path& path, const nlohmann::json& j) {
  io::writeJsonFile(path, j);
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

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
          {"length_scale_m", m.lengthScale},
          {"signal_sigma_m", m.signalSigma},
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
                                              "length_scale_m",
                                              "signal_sigma_m",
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
  if (const auto it = j.find("shapes"); it != j.end()) {
    if (!it->is_string() || (it->get<std::string>() != "refit" && it->get<std::string>() != "sampled")) {
      fail("shapes", "must be \"refit\" (each fruit's sphere re-fitted per sweep) or \"sampled\" (in the posterior)");
    }
    s.shapes = it->get<std::string>() == "sampled" ? ShapeInference::Sampled : ShapeInference::Refit;
  }
  number(j, "length_scale_m", 1e-4, 1.0, s.model.lengthScale);
  number(j, "signal_sigma_m", 1e-5, 1.0, s.model.signalSigma);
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

namespace {

/// The share of 400 Fibonacci directions about `centre` within some part's cap: the cone from the centre through the
/// part's observations (its half-angle the widest of them from the part's centroid, plus 3° for the gaps between
/// them).
double coveredFraction(const std::vector<PartObservation>& observations, const std::vector<std::uint32_t>& indices,
                       const Eigen::Vector3d& centre) {
  struct Cap {
    Eigen::Vector3d axis;
    double cosHalfAngle;
  };
  std::vector<Cap> caps;
  for (const std::uint32_t i : indices) {
    const PartObservation& o = observations[i];
    const Eigen::Vector3d axis = o.centroid - centre;
    if (!(axis.norm() > 1e-9)) {
      continue;
    }
    const Eigen::Vector3d a = axis.normalized();
    double widest = 0.0;
    for (const auto& p : o.points) {
      const Eigen::Vector3d d = p - centre;
      if (d.norm() > 1e-9) {
        widest = std::max(widest, std::acos(std::clamp(a.dot(d.normalized()), -1.0, 1.0)));
      }
    }
    caps.push_back({a, std::cos(std::min(std::numbers::pi, widest + 3.0 * std::numbers::pi / 180.0))});
  }
  if (caps.empty()) {
    return 0.0;
  }
  constexpr int kDirections = 400;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  int covered = 0;
  for (int k = 0; k < kDirections; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kDirections;
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d d(ring * std::cos(golden * k), ring * std::sin(golden * k), z);
    covered +=
        std::any_of(caps.begin(), caps.end(), [&](const Cap& c) { return c.axis.dot(d) >= c.cosHalfAngle; }) ? 1 : 0;
  }
  return static_cast<double>(covered) / kDirections;
}

}  // namespace

void measureSphereFit(const std::vector<PartObservation>& observations,
                      const std::vector<std::uint32_t>& observationIndices, AppleEstimate& apple) {
  double squared = 0.0;
  std::size_t points = 0;
  double agreement = 0.0;
  for (const std::uint32_t i : observationIndices) {
    const PartObservation& o = observations[i];
    for (const auto& p : o.points) {
      const double d = (p - apple.centre).norm() - apple.radius;
      squared += d * d;
      ++points;
    }
    const Eigen::Vector3d out = o.centroid - apple.centre;
    agreement += out.norm() > 1e-9 ? o.normal.dot(out.normalized()) : 0.0;
  }
  apple.fitRms = points > 0 ? std::sqrt(squared / static_cast<double>(points)) : 0.0;
  apple.normalAgreement = observationIndices.empty() ? 1.0 : agreement / static_cast<double>(observationIndices.size());
  apple.seenFraction = coveredFraction(observations, observationIndices, apple.centre);
}

bool looksLikeASphere(const AppleEstimate& a, const SegmentationConfig& config) {
  return a.normalAgreement >= config.minNormalAgreement && a.fitRms <= config.maxFitRms;
}

std::vector<Sample> carryOver(const SegmentationResult& previous, const std::vector<PartObservation>& now,
                              double reach) {
  std::vector<Sample> starts;
  const auto& before = previous.observations;
  // Each new part's nearest previous part (or none within reach).
  std::vector<std::int64_t> nearest(now.size(), -1);
  for (std::size_t i = 0; i < now.size(); ++i) {
    double best = reach * reach;
    for (std::size_t j = 0; j < before.size(); ++j) {
      const double d = (now[i].centroid - before[j].centroid).squaredNorm();
      if (d <= best) {
        best = d;
        nearest[i] = static_cast<std::int64_t>(j);
      }
    }
  }
  for (const Sample& last : previous.run.finalStates) {
    if (last.assignment.size() != before.size()) {
      continue;
    }
    Sample start;
    start.chain = last.chain;
    start.spheres = last.spheres;
    start.assignment.assign(now.size(), -1);
    for (std::size_t i = 0; i < now.size(); ++i) {
      if (nearest[i] >= 0) {
        start.assignment[i] = last.assignment[static_cast<std::size_t>(nearest[i])];
      }
    }
    starts.push_back(std::move(start));
  }
  return starts;
}

namespace {

SegmentationResult segment(const perception::PartSet& parts, const core::PointCloud& map,
                           const SensorViewpoints& viewpoints, const SegmentationConfig& config,
                           const SegmentationResult* previous, const core::Progress& progress,
                           const std::stop_token& stop, const SampleSink& sink, const core::PointCloud* seen) {
  const auto start = std::chrono::steady_clock::now();
  SegmentationResult result;
  result.method = config.method;
  result.config = config;
  result.continued = previous != nullptr;
  result.observations =
      observationsFromParts(parts, partViewpoints(parts, map, viewpoints), config.observationsPerPart);
  if (config.method == "baseline") {
    progress.report(0.0, "baseline: clusters and RANSAC spheres");
    const auto spheres = baselineSpheres(map, config.baseline);
    std::size_t inFront = 0;
    std::size_t loose = 0;
    for (const auto& b : spheres) {
      // The same post-filters as DP-GPIS's: the reporting radius window, and the sphere behind the surface it fits
      // (most of its parts face the sensor from the sphere's outside: a concave patch is no apple).
      if (b.sphere.radius < config.minReportedRadius || b.sphere.radius > config.maxReportedRadius) {
        continue;
      }
      AppleEstimate a;
      a.id = static_cast<int>(result.apples.size());
      a.centre = b.sphere.centre;
      a.radius = a.radiusLow = a.radiusHigh = a.radiusMean = a.radiusQ25 = a.radiusQ75 = b.sphere.radius;
      a.centreLow = a.centreHigh = a.centreQ25 = a.centreQ75 = b.sphere.centre;  // the baseline has no intervals
      std::size_t facingOut = 0;
      std::vector<std::uint32_t> members;
      for (std::size_t i = 0; i < result.observations.size(); ++i) {
        const auto& o = result.observations[i];
        if (std::abs(b.sphere.signedDistance(o.centroid)) < 2.0 * config.baseline.inlierDistance) {
          a.partIds.push_back(o.part);
          members.push_back(static_cast<std::uint32_t>(i));
          facingOut += (o.centroid - b.sphere.centre).dot(o.normal) > 0.0 ? 1 : 0;
        }
      }
      if (2 * facingOut < a.partIds.size()) {
        ++inFront;
        continue;
      }
      measureSphereFit(result.observations, members, a);
      if (!looksLikeASphere(a, config)) {
        ++loose;
        continue;
      }
      a.parts = static_cast<int>(a.partIds.size());
      result.apples.push_back(std::move(a));
    }
    if (loose > 0) {
      result.warnings.push_back(std::to_string(loose) +
                                " baseline sphere(s) dropped: their parts do not look like a sphere (loose fit or "
                                "normals that disagree)");
    }
    if (inFront > 0) {
      result.warnings.push_back(
          std::to_string(inFront) +
          " baseline sphere(s) dropped: in front of the surface they fit (concave from the sensor)");
    }
    progress.report(1.0, "done");
  } else {
    if (result.observations.empty()) {
      result.warnings.push_back("no parts to segment: no apples");
    } else {
      progress.report(0.0, "Gibbs sampling");
      PartObservationSet set(result.observations, config.sampler.model);
      if (seen != nullptr && config.sampler.shapes == ShapeInference::Sampled && config.shapeFreeSpace.enabled()) {
        set.setFreeSpace(std::make_shared<const FreeSpaceMap>(*seen, viewpoints, config.shapeFreeSpace));
      }
      std::atomic<int> sweeps{0};
      const int total = config.sampler.sweeps * std::max(1, config.sampler.chains);
      const SampleSink relay = [&](const Sample& s) {
        const int done = ++sweeps;
        progress.report(0.9 * done / total,
                        "sweep " + std::to_string(s.sweep + 1) + " of " + std::to_string(config.sampler.sweeps) +
                            ", chain " + std::to_string(s.chain + 1) + ": " + std::to_string(s.components) + " fruit");
        if (sink) {
          sink(s);
        }
      };
      result.run = runSampler(set, config.sampler, relay, stop,
                              previous != nullptr ? carryOver(*previous, result.observations) : std::vector<Sample>{});
      core::throwIfStopRequested(stop);
      if (result.run.samples.empty()) {
        result.warnings.push_back("the sampler kept no samples (fewer sweeps than the burn-in?)");
      }
      progress.report(0.9, "summarising the posterior");
      SummaryOptions reading;
      reading.minParts = config.minPartsPerObject;
      reading.minPoints = config.minPointsPerObject;
      reading.frameSigma = config.frameSigma;
      for (const PartObservation& o : result.observations) {
        reading.partPoints.push_back(o.memberPoints);
      }
      result.posterior = summarise(result.run.samples, set.size(), reading);
      std::size_t loose = 0;
      for (const ObjectEstimate& o : result.posterior.objects) {
        if (o.probability < config.minProbability || o.radius < config.minReportedRadius ||
            o.radius > config.maxReportedRadius) {
          continue;  // not reported as an apple; its parts keep their association (cluster, object)
        }
        AppleEstimate a;
        a.id = o.id;
        a.centre = o.centre;
        a.centreStd = o.centreStd;
        a.radius = o.radius;
        a.radiusLow = o.radiusLow;
        a.radiusHigh = o.radiusHigh;
        a.radiusStd = o.radiusStd;
        a.radiusMean = o.radiusMean;
        a.radiusQ25 = o.radiusQ25;
        a.radiusQ75 = o.radiusQ75;
        a.centreLow = o.centreLow;
        a.centreHigh = o.centreHigh;
        a.centreQ25 = o.centreQ25;
        a.centreQ75 = o.centreQ75;
        a.probability = o.probability;
        for (const std::uint32_t p : o.parts) {
          a.partIds.push_back(result.observations[p].part);
        }
        a.parts = static_cast<int>(a.partIds.size());
        measureSphereFit(result.observations, o.parts, a);
        if (!looksLikeASphere(a, config)) {
          ++loose;
          continue;  // like a low-probability object: its parts keep their association
        }
        if (config.surfaces) {
          std::vector<Eigen::Vector3d> points;
          for (const std::uint32_t p : o.parts) {
            for (const auto& x : result.observations[p].points) {
              points.push_back(x);
            }
          }
          result.surfaces.push_back(reconstructSurface(points, Sphere{o.centre, o.radius}, config.sampler.model));
        }
        result.apples.push_back(std::move(a));
      }
      if (loose > 0) {
        result.warnings.push_back(std::to_string(loose) +
                                  " object(s) not reported: their parts do not look like a sphere (loose fit or "
                                  "normals that disagree)");
      }
      if (result.apples.empty()) {
        result.warnings.push_back("no part group reached " + std::to_string(config.minPartsPerObject) +
                                  " parts with enough probability: no apples (everything looks like background)");
      }
      progress.report(1.0, "done");
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

SegmentationResult segmentParts(const perception::PartSet& parts, const core::PointCloud& map,
                                const SensorViewpoints& viewpoints, const SegmentationConfig& config,
                                const core::Progress& progress, const std::stop_token& stop, const SampleSink& sink,
                                const core::PointCloud* seen) {
  return segment(parts, map, viewpoints, config, nullptr, progress, stop, sink, seen);
}

SegmentationResult segmentPartsContinuing(const perception::PartSet& parts, const core::PointCloud& map,
                                          const SensorViewpoints& viewpoints, const SegmentationConfig& config,
                                          const SegmentationResult& previous, const core::Progress& progress,
                                          const std::stop_token& stop, const SampleSink& sink,
                                          const core::PointCloud* seen) {
  return segment(parts, map, viewpoints, config, &previous, progress, stop, sink, seen);
}

void applyFreeSpace(SegmentationResult& result, const core::PointCloud& seen, const SensorViewpoints& viewpoints) {
  const auto start = std::chrono::steady_clock::now();
  const FreeSpaceOptions& options = result.config.freeSpace;
  std::vector<Sphere> spheres;
  for (const AppleEstimate& a : result.apples) {
    spheres.push_back({a.centre, a.radius});
  }
  const std::vector<FreeSpaceEvidence> evidence = freeSpaceEvidence(spheres, seen, viewpoints, options);
  const bool withSurfaces = result.surfaces.size() == result.apples.size();
  std::vector<AppleEstimate> kept;
  std::vector<SurfaceMesh> keptSurfaces;
  for (std::size_t i = 0; i < result.apples.size(); ++i) {
    AppleEstimate& a = result.apples[i];
    a.freeSpaceRays = evidence[i].rays;
    a.seenThrough = evidence[i].fraction();
    if (a.freeSpaceRays >= options.minRays && a.seenThrough > options.maxSeenThrough) {
      continue;
    }
    kept.push_back(std::move(a));
    if (withSurfaces) {
      keptSurfaces.push_back(std::move(result.surfaces[i]));
    }
  }
  const std::size_t dropped = result.apples.size() - kept.size();
  if (dropped > 0) {
    result.warnings.push_back(std::to_string(dropped) + " apple(s) not reported: the cameras saw through more than " +
                              std::to_string(static_cast<int>(std::lround(100.0 * options.maxSeenThrough))) +
                              " % of their silhouette (free space where the sphere would be)");
  }
  result.apples = std::move(kept);
  if (withSurfaces) {
    result.surfaces = std::move(keptSurfaces);
  }
  result.freeSpaceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.seconds += result.freeSpaceSeconds;
}

nlohmann::json applesJson(const SegmentationResult& r) {
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& a : r.apples) {
    apples.push_back({{"id", a.id},
                      {"center", vec(a.centre)},
                      {"center_std", vec(a.centreStd)},
                      {"radius", a.radius},
                      {"radius_ci", {a.radiusLow, a.radiusHigh}},
                      {"radius_mean", a.radiusMean},
                      {"radius_std", a.radiusStd},
                      {"radius_ci50", {a.radiusQ25, a.radiusQ75}},
                      {"center_ci", {vec(a.centreLow), vec(a.centreHigh)}},
                      {"center_ci50", {vec(a.centreQ25), vec(a.centreQ75)}},
                      {"diameter_mm", 2000.0 * a.radius},
                      {"free_space_rays", a.freeSpaceRays},
                      {"seen_through", a.seenThrough},
                      {"diameter_ci_mm", {2000.0 * a.radiusLow, 2000.0 * a.radiusHigh}},
                      {"n_parts", a.parts},
                      {"probability", a.probability},
                      {"fit_rms_m", a.fitRms},
                      {"normal_agreement", a.normalAgreement},
                      {"seen_fraction", a.seenFraction}});
  }
  return {{"format", "pomeseg-apples"}, {"version", 1},    {"frame", "base"}, {"units", "m"},
          {"method", r.method},         {"apples", apples}};
}

void writeSegmentation(const std::filesystem::path& directory, const SegmentationResult& r,
                       nlohmann::json segmentation) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  writeJson(directory / "apples.json", applesJson(r));
  segmentation["method"] = r.method;
  segmentation["config"] = segmentationConfigToJson(r.config);
  if (r.method == "dp-gpis" && !r.observations.empty()) {
    auto& parts = segmentation["parts"];
    for (std::size_t i = 0; i < r.observations.size() && i < parts.size(); ++i) {
      parts[i]["entropy"] = i < r.posterior.entropy.size() ? r.posterior.entropy[i] : 0.0;
      parts[i]["cluster"] = i < r.posterior.cluster.size() ? r.posterior.cluster[i] : -1;
      parts[i]["object"] = i < r.posterior.object.size() ? r.posterior.object[i] : -1;
      parts[i]["background_probability"] =
          i < r.posterior.backgroundProbability.size() ? r.posterior.backgroundProbability[i] : 1.0;
      parts[i]["association_probability"] =
          i < r.posterior.associationProbability.size() ? r.posterior.associationProbability[i] : 1.0;
      parts[i]["normal"] = vec(r.observations[i].normal);
    }
    nlohmann::json traces = nlohmann::json::array();
    for (std::size_t c = 0; c < r.run.logJointTrace.size(); ++c) {
      traces.push_back({{"chain", c}, {"log_joint", r.run.logJointTrace[c]}, {"components", r.run.componentTrace[c]}});
    }
    segmentation["samples"] = {
        {"chains", r.config.sampler.chains},
        {"sweeps", r.run.sweepsDone},
        {"burn_in", r.config.sampler.burnIn},
        {"kept", r.run.samples.size()},
        {"seconds", r.run.seconds},
        {"seconds_per_sweep", r.run.secondsPerSweep},
        {"new_fruit_table_seconds", r.run.newFruitSeconds},
        {"stopped", r.run.stopped},
        {"continued", r.continued},
        {"point_estimate", {{"sample", r.posterior.chosenSample}, {"loss", "binder (Dahl 2006)"}}},
        {"traces", traces}};
    nlohmann::json co = nlohmann::json::array();
    for (const auto& [a, b, p] : r.posterior.coassociation) {
      co.push_back({a, b, p});
    }
    segmentation["coassociation"] = co;
  }
  if (r.method == "dp-gpis") {  // which reported apple each part is in (-1: none)
    auto& parts = segmentation["parts"];
    for (auto& p : parts) {
      p["apple"] = -1;
    }
    for (const auto& a : r.apples) {
      for (const std::uint32_t id : a.partIds) {
        if (id < parts.size()) {
          parts[id]["apple"] = a.id;
        }
      }
    }
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& a : r.apples) {
    objects.push_back({{"id", a.id},
                       {"parts", a.partIds},
                       {"probability", a.probability},
                       {"center", vec(a.centre)},
                       {"radius", a.radius}});
  }
  segmentation["objects"] = objects;
  writeJson(directory / "segmentation.json", segmentation);
  if (!r.surfaces.empty()) {
    std::filesystem::create_directories(directory / "surfaces", ec);
    for (std::size_t i = 0; i < r.surfaces.size() && i < r.apples.size(); ++i) {
      writeSurfacePly(directory / "surfaces" / (std::to_string(r.apples[i].id) + ".ply"), r.surfaces[i]);
    }
  }
}

}  // namespace pomeseg::segmentation
