/// @brief Refining a view's arm-reported pose by point-to-plane ICP against the map, with acceptance checks.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"

#include <memory>
#include <numbers>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::perception {

struct RegistrationOptions {
  bool enabled = true;
  double voxel = 0.005;                                      ///< m: source and target are down-sampled to this
  std::size_t maxSourcePoints = 4000;                        ///< a fixed-seed random subset of the source beyond this
  std::vector<double> distances{0.03, 0.015, 0.008, 0.004};  ///< coarse-to-fine correspondence distance (m)
  int iterationsPerStage = 10;         ///< at most; a stage ends once an update is below the two limits below
  double convergedTranslation = 2e-4;  ///< m
  double convergedRotation = 1e-3;     ///< rad about the view's centroid (0.06°, ~0.3 mm at its edge)
  int threads = 0;                     ///< correspondence search threads (0 = all cores)
  int normalNeighbours = 12;           ///< k for the target's normals
  // Acceptance: a refinement replaces the prior only if all hold.
  double maxRmsResidual = 0.003;           ///< m, point-to-plane RMS of the inliers at the last stage
  double minInlierRatio = 0.15;            ///< share of source points with a target point within 2 × the last distance
  double maxCorrectionTranslation = 0.03;  ///< m from the prior
  double maxCorrectionRotation = 5.0 * std::numbers::pi / 180.0;  ///< rad from the prior
};

struct RegistrationResult {
  core::Pose prior = core::Pose::Identity();
  core::Pose refined = core::Pose::Identity();  ///< what ICP found (even if rejected)
  core::Pose pose = core::Pose::Identity();     ///< refined if accepted, else the prior
  bool converged = false;
  bool accepted = false;
  std::string decision;      ///< "accepted", or why the prior was kept
  double rmsResidual = 0.0;  ///< m
  double inlierRatio = 0.0;
  double correctionTranslation = 0.0;  ///< m, |refined - prior|
  double correctionRotation = 0.0;     ///< rad
  int iterations = 0;
  std::size_t sourcePoints = 0;
  std::size_t targetPoints = 0;
};

/// A registration target: a cloud with normals and a search tree, built once, used by many views.
/// Threading: immutable after construction; registerView() calls may share it.
class RegistrationTarget {
 public:
  /// `cloudInBase` is down-sampled to options.voxel unless `alreadyReduced`.
  RegistrationTarget(const core::PointCloud& cloudInBase, const RegistrationOptions& options,
                     bool alreadyReduced = false);
  ~RegistrationTarget();
  RegistrationTarget(const RegistrationTarget&) = delete;
  RegistrationTarget& operator=(const RegistrationTarget&) = delete;
  [[nodiscard]] std::size_t size() const;
  struct Impl;
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Registers `sourceInCamera` (one view, camera optical frame) to the target, starting from
/// `prior` (the camera pose the arm reported): point-to-plane ICP with coarse-to-fine
/// correspondence distances, each step a damped Gauss–Newton solve (so degenerate geometry, a
/// flat wall say, cannot produce NaN: it just does not move along the unobservable directions).
/// The target's normals and search tree come from PCL. Never throws for bad geometry: a failure
/// is a result with `accepted = false` and the reason.
[[nodiscard]] RegistrationResult registerView(const core::PointCloud& sourceInCamera, const core::Pose& prior,
                                              const RegistrationTarget& target, const RegistrationOptions& options,
                                              const std::stop_token& stop = {});

}  // namespace pomeseg::perception
