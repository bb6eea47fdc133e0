/// @brief segmentParts: from supervoxel parts to apples — the DP-GPIS sampler (or the baseline) and its outputs.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/progress.h"
#include "engine/perception/supervoxels.h"
#include "engine/segmentation/baseline.h"
#include "engine/segmentation/free_space.h"
#include "engine/segmentation/free_space_map.h"
#include "engine/segmentation/part_observations.h"
#include "engine/segmentation/posterior.h"
#include "engine/segmentation/sampler.h"
#include "engine/segmentation/surface.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::segmentation {

struct SegmentationConfig {
  std::string method = "dp-gpis";  ///< or "baseline"
  SamplerConfig sampler;
  int observationsPerPart = 4;
  int minPartsPerObject = 3;  ///< objects need at least this many parts (the paper's minimum)
  /// Fruit with fewer map points than this are clutter when the posterior is read (summarise's SummaryOptions): on
  /// tuning seeds 1-6, nine in ten fruit under 30 points were a few leaf patches held with certainty
  /// (docs/segmentation.md, "Clutter"). In map points of the map's voxel (3 mm by default: 30 points ≈ 2.7 cm²).
  std::size_t minPointsPerObject = 30;
  /// Objects less probable than this are not reported (their parts count as background). 0.85: on
  /// simulated scans, true apples reach ≥ 0.96 unless barely visible, false ones 0.5–0.8.
  double minProbability = 0.85;
  /// Objects whose posterior mean radius is outside this range are not reported as apples (m):
  /// piles of leaves can look like one large sphere; apples are 35–45 mm (the paper's cultivars).
  double minReportedRadius = 0.025;
  double maxReportedRadius = 0.06;
  /// Objects whose parts do not look like a sphere are not reported (either method): a pile of leaves that passed the
  /// colour filter fits a sphere loosely and its parts' normals disagree with it. Chosen on tuning seeds 1-6 of
  /// trellis-demo and trellis-dense, under realistic and white light (docs/segmentation.md): true apples have a mean
  /// normal agreement above 0.71-0.76 (95 %), leaf piles a median of 0.64. The RMS bound is loose on purpose: the
  /// real apple of tests/data fits its sphere to 4.7 mm (real fruit is not a sphere), simulated apples to 3.1 mm.
  double minNormalAgreement = 0.7;
  double maxFitRms = 0.006;
  bool surfaces = true;
  BaselineOptions baseline;
  /// Apples the cameras saw through are not reported (scan::segmentScan measures it against the map before the
  /// colour filter; docs/segmentation.md, "Free space").
  FreeSpaceOptions freeSpace;
  /// Sampled shapes: free space as a factor of each fruit's likelihood inside the sphere moves (needs the map before
  /// the colour filter, `seen` of segmentParts; docs/segmentation.md, "Free space in the sphere moves").
  FreeSpaceTerm shapeFreeSpace;
  /// m per axis: the error of the map's frame against the robot's base (hand-eye and kinematic calibration), the same
  /// for every apple of a scan and so invisible to the sampler. The centre intervals are of the centre in the base
  /// frame, so they include it (summarise's frameSigma). 0: intervals of the centre in the map's frame (a cloud in its
  /// own sensor frame). 2 mm: a typical hand-eye calibration residual (docs/hardware.md); on tuning seeds 1–6 it
  /// brought the sampled shapes' centre coverage at 90 % from 0.71 / 0.89 to 0.90 / 0.94 (3 mm: 0.95 / 0.98).
  double frameSigma = 0.002;
};

[[nodiscard]] nlohmann::json segmentationConfigToJson(const SegmentationConfig& config);
/// Reads the "segmentation" object of a pipeline config; unknown keys are errors (InputError).
/// `base` supplies the values the object leaves out.
[[nodiscard]] SegmentationConfig segmentationConfigFromJson(const nlohmann::json& json, const std::string& source,
                                                            const SegmentationConfig& base = {});

/// One apple, whatever the method.
/// What an apple's intervals are: the posterior's credible intervals (sampled shapes), the spread of the sphere over
/// the assignments alone (refit shapes: on a stable assignment a point, not a credible interval), or none (the
/// baseline).
enum class IntervalKind { Posterior, AssignmentsOnly, None };
[[nodiscard]] const char* intervalKindName(IntervalKind kind);

struct AppleEstimate {
  int id = 0;
  IntervalKind intervals = IntervalKind::Posterior;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreStd = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double radiusLow = 0.0;  ///< 90 % credible interval (5th, 95th percentiles)
  double radiusHigh = 0.0;
  double radiusStd = 0.0;
  double radiusMean = 0.0;
  double radiusQ25 = 0.0;  ///< 50 % credible interval
  double radiusQ75 = 0.0;
  Eigen::Vector3d centreLow = Eigen::Vector3d::Zero();  ///< per axis, 90 % ...
  Eigen::Vector3d centreHigh = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreQ25 = Eigen::Vector3d::Zero();  ///< ... and 50 % credible intervals
  Eigen::Vector3d centreQ75 = Eigen::Vector3d::Zero();
  int parts = 0;
  double probability = 1.0;
  std::vector<std::uint32_t> partIds;
  /// How sphere-like its parts are: the RMS distance of their observation points from the sphere (m), and the mean
  /// cosine between each part's outward normal and the direction from the centre to it (1: a convex cap).
  double fitRms = 0.0;
  double normalAgreement = 1.0;
  /// Share of the sphere's surface its parts cover (each part a cap through its observations, seen from the centre):
  /// an estimate of how much of the apple the scan saw, from the data alone (evaluation compares it with the truth's
  /// visible fraction).
  double seenFraction = 0.0;
  /// Free-space evidence (applyFreeSpace): rays through the core of its silhouette, and the share of them that ended
  /// beyond its near surface (0 when not measured).
  int freeSpaceRays = 0;
  double seenThrough = 0.0;
};

/// fitRms and normalAgreement of the parts `observationIndices` of `observations` against the sphere (centre, radius).
void measureSphereFit(const std::vector<PartObservation>& observations,
                      const std::vector<std::uint32_t>& observationIndices, AppleEstimate& apple);
/// Whether a measured estimate passes the shape post-filter (minNormalAgreement, maxFitRms).
[[nodiscard]] bool looksLikeASphere(const AppleEstimate& apple, const SegmentationConfig& config);

struct SegmentationResult {
  std::string method;
  SegmentationConfig config;
  std::vector<PartObservation> observations;
  SamplerRun run;       ///< dp-gpis only
  Posterior posterior;  ///< dp-gpis only
  std::vector<AppleEstimate> apples;
  std::vector<SurfaceMesh> surfaces;  ///< parallel to apples (dp-gpis, when enabled)
  double seconds = 0.0;               ///< sampling and summarising, with the free-space test when applied
  double freeSpaceSeconds = 0.0;      ///< of which the free-space test (applyFreeSpace)
  bool continued = false;             ///< the chains continued a previous posterior (segmentPartsContinuing)
  std::vector<std::string> warnings;
};

/// `map` is the filtered map the parts were made from (the baseline works on its points);
/// `viewpoints` says where the sensor was for each view, to orient part normals outwards.
/// No parts, one part, or everything in the background are valid inputs with a clear result.
/// `seen`, when given: the map before the colour filter, for the free-space factor of sampled shapes.
[[nodiscard]] SegmentationResult segmentParts(const perception::PartSet& parts, const core::PointCloud& map,
                                              const SensorViewpoints& viewpoints, const SegmentationConfig& config,
                                              const core::Progress& progress = {}, const std::stop_token& stop = {},
                                              const SampleSink& sink = {}, const core::PointCloud* seen = nullptr);

/// A streaming posterior's start: each chain's last state of `previous` carried over to the parts `now` (a new view
/// re-made the supervoxels): every new part takes the label and sphere its nearest previous part had (centroids
/// within `reach`), parts in new places start in the background and the first sweep draws them from their
/// conditional. One start per chain of `previous`.
[[nodiscard]] std::vector<Sample> carryOver(const SegmentationResult& previous, const std::vector<PartObservation>& now,
                                            double reach = 0.015);

/// segmentParts continuing from `previous` (the last view's result) instead of starting every chain in the
/// background: the same model and outputs, reached in fewer sweeps (config.sampler.sweeps and burnIn as given).
[[nodiscard]] SegmentationResult segmentPartsContinuing(
    const perception::PartSet& parts, const core::PointCloud& map, const SensorViewpoints& viewpoints,
    const SegmentationConfig& config, const SegmentationResult& previous, const core::Progress& progress = {},
    const std::stop_token& stop = {}, const SampleSink& sink = {}, const core::PointCloud* seen = nullptr);

/// Measures every apple's free-space evidence against `seen` (the map before the colour filter) and drops the apples
/// seen through more than config.freeSpace.maxSeenThrough, with their surfaces (a warning says how many).
void applyFreeSpace(SegmentationResult& result, const core::PointCloud& seen, const SensorViewpoints& viewpoints);

/// Writes apples.json, adds objects / per-part entropy / samples to `segmentation` (the parts
/// JSON of the perception stage) and writes it as segmentation.json, and surfaces/<id>.ply.
void writeSegmentation(const std::filesystem::path& directory, const SegmentationResult& result,
                       nlohmann::json segmentation);

/// apples.json of a result (frame "base", units "m").
[[nodiscard]] nlohmann::json applesJson(const SegmentationResult& result);

}  // namespace pomeseg::segmentation
