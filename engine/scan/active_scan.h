/// @brief runActiveScan: the paper's scan loop — snapshot, trellis plane, next view, plan and move the arm, capture,
/// repeat.
#pragma once

#include "engine/core/progress.h"
#include "engine/core/rgbd_frame.h"
#include "engine/devices/arm_controller.h"
#include "engine/devices/camera_source.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/kinematics.h"
#include "engine/segmentation/segmentation.h"

#include <functional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::scan {

/// A planned, validated move shown before it is executed.
struct MovePreview {
  int view = 0;                                  ///< index of the view it moves to
  core::Pose target = core::Pose::Identity();    ///< the camera pose of the view
  const devices::MoveResult* planned = nullptr;  ///< stage "planned": planner, attempts, path
  double speedScale = 0.5;
};

enum class PreviewDecision {
  Execute,  ///< follow the previewed path
  Skip,     ///< reject this candidate; the next best is tried
};

/// Decides on a preview; may block (the operator) and throws core::Cancelled on a stop request.
using PreviewCallback = std::function<PreviewDecision(const MovePreview&)>;

/// The interim posterior's settings for a run segmented with `final`: the same model, shapes and priors, one chain of
/// 40 sweeps (15 burn-in), no surfaces; always the sampler (its entropy scores the candidates).
[[nodiscard]] segmentation::SegmentationConfig interimConfig(const segmentation::SegmentationConfig& final);

struct ActiveScanOptions {
  int views = 5;  ///< frames to capture, the first at `startView`
                  /// Where the first snapshot is taken (the camera facing the row, before anything is known of
                  /// it); nullopt: where the arm is. Default: 0.42 m forward, 0.3 m up, looking along +x.
  std::optional<core::Pose> startView = robot::startViewFacingTheRow();
  planning::ViewSelection selection = planning::ViewSelection::Farthest;
  planning::ViewSphereOptions sphere;
  planning::PlaneFitOptions plane;
  std::string planner = "ranked+rrt";
  double planTimeout = 2.0;  ///< s per move
  double speedScale = 0.5;
  int attemptsPerView = 4;    ///< candidates tried (best first) before a view is given up
  double canopyVoxel = 0.03;  ///< m: the map's points become planning obstacles at this size
  perception::PipelineConfig pipeline = perception::defaultPipelineConfig();
  /// The quick segmentation between views (information mode, streamPosterior): scan::interimConfig of the run's.
  segmentation::SegmentationConfig interim = interimConfig(segmentation::SegmentationConfig{});
  /// Information mode: sweeps (and a third as burn-in) of an interim posterior that continues the last view's chains
  /// — they start near the posterior, so a third of a fresh run's sweeps gives the same answer (streaming_test).
  int interimContinuedSweeps = 15;
  /// Update the interim posterior after every view in any selection mode (information mode always does): the
  /// result's `posterior` is then the last one, which the final segmentation continues (scan::segmentScan).
  bool streamPosterior = false;
  bool keepFrames = false;  ///< keep the captured frames in the result (experiments)
  /// Where the camera sits on the hand (a calibrated mount file, robot::readMountFile, or the nominal bracket): the
  /// viewpoints are reached, and the camera's body checked for collisions, with it.
  robot::CameraMount mount;
  /// Set: every move is planned first (execute = false), shown, and executed as previewed
  /// (the path is validated again) or skipped. Empty: plan and execute in one request.
  PreviewCallback preview;
};

/// One captured view and how the arm got there.
struct ActiveView {
  int index = 0;
  core::Pose camera = core::Pose::Identity();  ///< where the arm says the camera is (FK)
  devices::MoveResult move;                    ///< empty stage for the first (no move)
  int candidates = 0;
  int reachable = 0;
  int attempts = 0;    ///< candidates tried for this view
  double score = 0.0;  ///< of the chosen candidate
  double selectionMs = 0.0;
  /// Information mode or streamPosterior: ms from the view's map to its updated interim posterior (the chains continued
  /// from the last view's, not restarted).
  double posteriorMs = 0.0;
  bool posteriorContinued = false;  ///< posteriorMs was a continued update (false: the first, fresh posterior)
  std::vector<planning::ViewCandidate> candidateList;  ///< as scored (unreachable ones say why)
  int chosen = -1;                                     ///< index of the candidate moved to
};

struct ActiveScanResult {
  std::vector<ActiveView> views;
  std::optional<planning::TrellisPlane> plane;
  perception::ScanPipeline pipeline;    ///< every view added; call finish()
  std::vector<core::RgbdFrame> frames;  ///< with keepFrames
  std::vector<std::string> warnings;
  /// The last interim posterior (information mode or streamPosterior; on the map before the last view).
  std::optional<segmentation::SegmentationResult> posterior;
};

/// Called after each captured view with the pipeline so far (its map) — GUI updates, experiments.
using ViewCallback = std::function<void(const ActiveView&, const perception::ScanPipeline& pipeline)>;

/// Captures `views` frames: the first where the arm is, then for each next view: refresh the
/// planning obstacles from the map (ArmController::setCanopy), generate candidates on the
/// viewing sphere of the trellis plane fitted to the first snapshot, pick one (farthest from
/// past poses, or most information), move there (trying the next best when a move fails), and
/// capture. A view that no candidate reaches ends the scan early with a warning. Throws
/// core::Cancelled on a stop request (the arm is stopped) and core::InputError when the arm or
/// camera is lost, with the reason.
[[nodiscard]] ActiveScanResult runActiveScan(devices::CameraSource& camera, devices::ArmController& arm,
                                             const ActiveScanOptions& options, const core::Progress& progress = {},
                                             const std::stop_token& stop = {}, const ViewCallback& onView = {});

/// Where the sensor was for each used view of a finished map (camera centres by view index, the
/// mean as the fallback): what segmentation orients part normals by.
[[nodiscard]] segmentation::SensorViewpoints sensorViewpoints(const perception::PipelineResult& result);

/// The unexplored canopy: a grid of `spacing` over the trellis plane's extent (widened by
/// `margin`), keeping the samples that no past camera had in its frustum (0.2–1.5 m) and with no
/// map point within `spacing`; each worth `weight`.
[[nodiscard]] std::vector<planning::InterestPoint> frontierPoints(
    const planning::TrellisPlane& plane, const core::PointCloud& map, const std::vector<core::Pose>& history,
    const core::CameraIntrinsics& intrinsics, double spacing = 0.05, double margin = 0.3, float weight = 0.5F);

/// Points worth seeing next, from a segmentation of the map so far: each part's voxels weighted
/// by its association entropy, and the unseen side of each apple (sphere samples with no map
/// point near them) weighted by the apple's probability.
[[nodiscard]] std::vector<planning::InterestPoint> interestPoints(const perception::PipelineResult& map,
                                                                  const segmentation::SegmentationResult& segmentation);

}  // namespace pomeseg::scan
