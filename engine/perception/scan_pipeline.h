/// @brief ScanPipeline: frames in, registered and filtered map and supervoxel parts out (paper Sections 2, 3.1).
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"
#include "engine/core/progress.h"
#include "engine/core/rgbd_frame.h"
#include "engine/perception/pipeline_config.h"
#include "engine/perception/pixel_rays.h"
#include "engine/perception/registration.h"
#include "engine/perception/supervoxels.h"
#include "engine/perception/voxel_map.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::perception {

/// What happened to one view.
struct ViewReport {
  int index = 0;
  double stamp = 0.0;
  bool used = false;
  std::string skipped;  ///< why the view was not used (bad frame), empty when used
  std::size_t rawPoints = 0;
  std::size_t keptPoints = 0;
  RegistrationResult registration;
  core::Pose finalPose = core::Pose::Identity();
  std::optional<core::Pose> truePose;  ///< for evaluation when the source knows it
  std::optional<core::PoseDifference> priorError;
  std::optional<core::PoseDifference> finalError;
  double backProjectionMs = 0.0;
  double filterMs = 0.0;
  double registrationMs = 0.0;
  double mapMs = 0.0;
  [[nodiscard]] double totalMs() const { return backProjectionMs + filterMs + registrationMs + mapMs; }
};

struct RegistrationSummary {
  std::size_t views = 0;
  std::size_t accepted = 0;
  std::size_t evaluated = 0;           ///< views with a true pose
  core::PoseDifference medianPrior;    ///< arm pose vs truth
  core::PoseDifference medianFinal;    ///< pipeline pose vs truth
  core::PoseDifference medianAligned;  ///< after the best rigid alignment of the whole trajectory to the truth
};

/// The outcome of a run. Every container may be empty (no usable input) but stays consistent.
struct PipelineResult {
  core::PointCloud mapFull;  ///< registered, outlier-filtered map; fields "label" (if known), "view"
  core::PointCloud map;      ///< after the colour filter; adds field "part" (supervoxel id, -1 none)
  PartSet parts;
  std::vector<ViewReport> views;
  core::Pose anchor = core::Pose::Identity();  ///< applied to every pose and point after registration
  RegistrationSummary summary;
  double colorFilterMs = 0.0;
  double supervoxelMs = 0.0;
  double totalMs = 0.0;
  std::vector<std::string> warnings;
  PipelineConfig config;

  /// The report.json object (timings, registration per view and summary, sizes, warnings).
  [[nodiscard]] nlohmann::json report() const;
};

/// Feed frames with addView(), then finish(). A bad frame (wrong size, no depth, bad intrinsics)
/// is skipped with its reason in the report; it never throws for data problems.
///
/// Threading: one thread drives a pipeline; snapshotMap() may be called between addView() calls
/// by the same thread (the GUI copies it and hands it over).
class ScanPipeline {
 public:
  explicit ScanPipeline(PipelineConfig config = defaultPipelineConfig());

  /// Registers and merges one frame. Throws core::Cancelled on a stop request.
  const ViewReport& addView(const core::RgbdFrame& frame, const std::stop_token& stop = {});
  /// Anchoring, colour filter and supervoxels; reports progress; throws core::Cancelled.
  [[nodiscard]] PipelineResult finish(const core::Progress& progress = {}, const std::stop_token& stop = {});
  /// A copy of the registered map so far.
  [[nodiscard]] core::PointCloud snapshotMap() const { return map_.toCloud(); }
  [[nodiscard]] const std::vector<ViewReport>& views() const { return views_; }
  [[nodiscard]] const PipelineConfig& config() const { return config_; }

 private:
  PipelineConfig config_;
  VoxelMap map_;
  VoxelMap registrationMap_;  ///< the map at the registration voxel: what views are registered against
  std::unique_ptr<PixelRays> rays_;
  std::vector<ViewReport> views_;
  bool anyLabels_ = false;
};

/// The map stages for a single cloud (segment --cloud): outlier removal, colour filter, supervoxels.
[[nodiscard]] PipelineResult processCloud(const core::PointCloud& cloud, const PipelineConfig& config,
                                          const core::Progress& progress = {}, const std::stop_token& stop = {});

}  // namespace pomeseg::perception
