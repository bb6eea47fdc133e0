/// @brief Apple detection metrics: one-to-one matching, precision / recall / F1, centre and radius errors, AUROC.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pomeseg::eval {

/// A predicted apple's credible intervals (empty: the method gives none, e.g. the baseline).
struct AppleIntervals {
  double radiusLow90 = 0.0;
  double radiusHigh90 = 0.0;
  double radiusLow50 = 0.0;
  double radiusHigh50 = 0.0;
  Eigen::Vector3d centreLow90 = Eigen::Vector3d::Zero();  ///< per axis
  Eigen::Vector3d centreHigh90 = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreLow50 = Eigen::Vector3d::Zero();
  Eigen::Vector3d centreHigh50 = Eigen::Vector3d::Zero();
};

struct PredictedApple {
  int id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double probability = 1.0;
  std::optional<AppleIntervals> intervals;
};

struct TrueApple {
  int id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double visibleFraction = 1.0;
};

struct Match {
  int predicted = 0;  ///< ids
  int truth = 0;
  double centreError = 0.0;      ///< m
  double radiusError = 0.0;      ///< m, |predicted − true|
  double diameterError = 0.0;    ///< m, predicted − true diameter (signed: > 0 too large)
  double visibleFraction = 0.0;  ///< of the true apple
  /// Whether the truth lies in the prediction's credible intervals (when it has them): the radius in its 90 % and
  /// 50 % intervals, and how many of the centre's three coordinates lie in theirs.
  bool hasIntervals = false;
  bool radiusIn90 = false;
  bool radiusIn50 = false;
  int centreAxesIn90 = 0;
  int centreAxesIn50 = 0;
};

/// Detection of the true apples whose visible fraction (the share of the surface any view saw) is in
/// [low, high): how many there are, how many were found, and the errors of those found.
struct VisibilityBin {
  double low = 0.0;
  double high = 1.0;
  std::size_t truths = 0;
  std::size_t matched = 0;
  double recall = 0.0;  ///< matched / truths (0 when the bin is empty)
  /// 2PR / (P + R) with P the overall precision: a false positive has no visible fraction, so every bin shares it.
  double f1 = 0.0;
  double medianCentreError = 0.0;  ///< m, over its matches (NaN when none)
  double medianRadiusError = 0.0;
  double diameterMae = 0.0;   ///< m, mean |predicted − true diameter| over its matches (NaN when none)
  double diameterBias = 0.0;  ///< m, mean signed diameter error (> 0: sizes come out too large)
};

/// The visibility bins every evaluation reports: 0–10, 10–25, 25–50 and 50–100 % of the surface seen.
[[nodiscard]] const std::vector<std::pair<double, double>>& visibilityBins();

struct DetectionMetrics {
  std::size_t predictions = 0;
  std::size_t truths = 0;         ///< all true apples
  std::size_t visibleTruths = 0;  ///< with visible_fraction ≥ the threshold (what recall counts)
  std::size_t matchedPredictions = 0;
  std::size_t matchedVisible = 0;
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double medianCentreError = 0.0;  ///< m, over matches
  double medianRadiusError = 0.0;  ///< m
  /// Fruit size as growers use it: the diameter's mean absolute error and mean signed error (bias), over every match
  /// (m; NaN when nothing matched).
  double diameterMae = 0.0;
  double diameterBias = 0.0;
  /// Over every true apple, however little of it was seen.
  double recallAll = 0.0;
  double f1All = 0.0;
  std::vector<VisibilityBin> bins;  ///< visibilityBins(), in order
  std::vector<Match> matches;
  /// Over the matches whose prediction has credible intervals: how many, and the share whose true radius (centre
  /// coordinates) lie in the 90 % and 50 % intervals — a calibrated posterior covers 90 % and 50 % (NaN when none).
  std::size_t intervalMatches = 0;
  double radiusCoverage90 = 0.0;
  double radiusCoverage50 = 0.0;
  double centreCoverage90 = 0.0;
  double centreCoverage50 = 0.0;
};

/// A prediction matches a true apple when their centres are within `matchFraction` of the true
/// radius; matching is one-to-one, closest pairs first. Precision counts predictions matched to
/// any true apple; recall counts true apples with visible_fraction ≥ `minVisible` that are matched
/// (the figure used so far); recallAll / f1All count every true apple; bins split them by visibility.
[[nodiscard]] DetectionMetrics evaluateDetections(const std::vector<PredictedApple>& predicted,
                                                  const std::vector<TrueApple>& truth, double minVisible = 0.25,
                                                  double matchFraction = 0.5);

/// Area under the ROC curve of `scores` for telling positives (true) from negatives (false);
/// ties count half. NaN when either class is empty.
[[nodiscard]] double auroc(const std::vector<double>& scores, const std::vector<bool>& positive);

/// Reads apples.json (throws core::InputError naming the file and field).
[[nodiscard]] std::vector<PredictedApple> readApples(const std::filesystem::path& path);
/// Reads the apples of scene_gt.json.
[[nodiscard]] std::vector<TrueApple> readTrueApples(const std::filesystem::path& path);

}  // namespace pomeseg::eval
