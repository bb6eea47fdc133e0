#include "engine/segmentation/segmentation.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"
#include "engine/perception/point_search.h"
#include "engine/segmentation/free_space_map.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <utility>

namespace pomeseg::segmentation {
namespace {

void writeJson(const std::filesystem::path& path, const nlohmann::json& j) {
  io::writeJsonFile(path, j);
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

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
      a.intervals = IntervalKind::None;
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
      std::vector<std::pair<std::vector<Eigen::Vector3d>, Sphere>> surfaceJobs;  ///< points and sphere per apple
      for (const ObjectEstimate& o : result.posterior.objects) {
        if (o.probability < config.minProbability || o.radius < config.minReportedRadius ||
            o.radius > config.maxReportedRadius) {
          continue;  // not reported as an apple; its parts keep their association (cluster, object)
        }
        AppleEstimate a;
        a.id = o.id;
        a.intervals =
            config.sampler.shapes == ShapeInference::Sampled ? IntervalKind::Posterior : IntervalKind::AssignmentsOnly;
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
          surfaceJobs.emplace_back(std::move(points), Sphere{o.centre, o.radius});
        }
        result.apples.push_back(std::move(a));
      }
      // The apples' surfaces are independent: reconstructed on all cores, in the apples' order.
      result.surfaces.resize(surfaceJobs.size());
      perception::parallelForEachItem(surfaceJobs.size(), config.sampler.threads, [&](std::size_t k) {
        result.surfaces[k] = reconstructSurface(surfaceJobs[k].first, surfaceJobs[k].second, config.sampler.model);
      });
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

const char* intervalKindName(IntervalKind kind) {
  switch (kind) {
    case IntervalKind::Posterior:
      return "posterior";
    case IntervalKind::AssignmentsOnly:
      return "assignments";
    case IntervalKind::None:
      return "none";
  }
  return "posterior";
}

nlohmann::json applesJson(const SegmentationResult& r) {
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& a : r.apples) {
    apples.push_back({{"id", a.id},
                      {"center", vec(a.centre)},
                      {"center_std", vec(a.centreStd)},
                      {"radius", a.radius},
                      {"intervals", intervalKindName(a.intervals)},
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
        {"shape_acceptance", r.run.shapeAcceptance},
        {"fruit_moves",
         {{"births", r.run.fruitMoves.births},
          {"births_accepted", r.run.fruitMoves.birthsAccepted},
          {"deaths", r.run.fruitMoves.deaths},
          {"deaths_accepted", r.run.fruitMoves.deathsAccepted}}},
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
