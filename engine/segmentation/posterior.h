/// @brief Summaries of the sampler's posterior: co-association, point estimate, objects, entropy, apple statistics.
#pragma once

#include "engine/segmentation/sampler.h"

#include <Eigen/Core>

#include <cstdint>
#include <tuple>
#include <vector>

namespace pomeseg::segmentation {

struct ObjectEstimate {
  int id = 0;
  std::vector<std::uint32_t> parts;                     ///< in the point estimate
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     ///< mean over the samples where the object exists
  Eigen::Vector3d centreStd = Eigen::Vector3d::Zero();  ///< per axis
  double radius = 0.0;                                  ///< posterior median over those samples
  double radiusStd = 0.0;
  double radiusLow = 0.0;   ///< 5th percentile (90% credible interval)
  double radiusHigh = 0.0;  ///< 95th percentile
  double radiusMean = 0.0;
  double radiusQ25 = 0.0;  ///< 50 % credible interval
  double radiusQ75 = 0.0;
  Eigen::Vector3d centreLow = Eigen::Vector3d::Zero();  ///< per axis: 5th and 95th percentiles (90 % intervals) ...
  Eigen::Vector3d centreHigh = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreQ25 = Eigen::Vector3d::Zero();  ///< ... and 25th and 75th (50 %)
  Eigen::Vector3d centreQ75 = Eigen::Vector3d::Zero();
  double probability = 0.0;  ///< share of samples in which this object exists (≥ minParts, most of its parts)
};

struct Posterior {
  std::size_t samples = 0;
  int chosenSample = -1;              ///< index into the samples of the point estimate
  double expectedLoss = 0.0;          ///< its posterior expected Binder loss (up to a constant)
  std::vector<std::int32_t> cluster;  ///< per part: its cluster in the point estimate (all sizes), or −1 (background)
  std::vector<std::int32_t> object;   ///< per part: object id (clusters with ≥ minParts), or −1
  std::vector<double> entropy;        ///< per part, bits, over {point-estimate clusters, other fruit, background}
  std::vector<double> backgroundProbability;  ///< per part
  /// Per part: the posterior probability of its association in the point estimate (its cluster, or the background
  /// for a background part) — what a calibrated sampler gets right that often.
  std::vector<double> associationProbability;
  std::vector<ObjectEstimate> objects;
  std::vector<std::tuple<std::uint32_t, std::uint32_t, float>> coassociation;  ///< (i < j, P) for P ≥ 0.01
};

/// The point estimate is the sampled partition that minimises the posterior expected Binder
/// loss Σ_{i<j} (δ_ij − P_ij)² (Dahl 2006; background parts count as singletons). Objects are its
/// clusters with at least `minParts` parts. Statistics of each object come from the samples'
/// components that hold most of its parts (so label switching between samples does not matter),
/// and each part's entropy is over which point-estimate cluster (or other fruit, or background)
/// the samples put it in — again label-switching free.
/// `frameSigma` (m, per axis): the error of the map's frame itself (hand-eye and kinematic calibration, the same for
/// every sample), so the centre's spread and intervals are those of the centre in the base frame: each sample's
/// centre convolved with N(0, frameSigma² I) (64 stratified normal quantiles per sample).
[[nodiscard]] Posterior summarise(const std::vector<Sample>& samples, std::size_t parts, int minParts,
                                  double frameSigma = 0.0);

/// What counts as an apple when the posterior is read, and the frame's error.
struct SummaryOptions {
  int minParts = 3;  ///< a sample's fruit is an apple when it holds at least this many parts ...
  /// ... and at least this many map points (by `partPoints`); smaller fruit are clutter and read as background
  /// everywhere in the summary (co-association, point estimate, entropy, association probability): the sampler
  /// explains a few tiny leaf patches by a fruit as readily as a cap of an apple (docs/segmentation.md, "Clutter").
  std::size_t minPoints = 0;
  std::vector<std::size_t> partPoints;  ///< per part: its map points (empty: the point rule is off)
  double frameSigma = 0.0;              ///< as in summarise above
};

/// As above, with fruit smaller than `options` read as background first.
[[nodiscard]] Posterior summarise(const std::vector<Sample>& samples, std::size_t parts, const SummaryOptions& options);

/// The samples with every fruit smaller than `options` (parts, points) moved to the background and the labels
/// renumbered in order of first appearance (sizes and spheres follow).
[[nodiscard]] std::vector<Sample> withoutClutter(const std::vector<Sample>& samples, const SummaryOptions& options);

}  // namespace pomeseg::segmentation
