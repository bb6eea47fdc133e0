/// @brief ScanSession: runs an active scan and its segmentation on a worker thread and reports views, moves, sweeps and
/// results to the GUI thread.
#pragma once

#include "engine/core/image.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/devices/arm_controller.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/sawyer.h"
#include "engine/segmentation/segmentation.h"
#include "widgets/view/scene_overlay.h"

#include <QImage>
#include <QObject>
#include <QString>
#include <QStringList>

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace pomeseg::widgets {

/// Where an active scan's frames come from.
enum class CameraChoice { Simulated, Ros };
/// "sim" / "ros" (as `pomeseg-cli scan --camera` and the saved settings spell them), and back.
[[nodiscard]] const char* cameraChoiceName(CameraChoice camera);
[[nodiscard]] std::optional<CameraChoice> cameraChoiceFromName(const QString& name);

/// Everything the Scan panel sets. Names (preset, planner) are the engine's own (sim::presetNames(),
/// planning::plannerNames()); the sampler's defaults are segmentation::SegmentationConfig's.
struct ScanSettings {
  QString preset = QStringLiteral("trellis-demo");
  std::uint64_t seed = 1;
  int views = 5;
  planning::ViewSelection selection = planning::ViewSelection::Farthest;
  QString planner = QStringLiteral("ranked+rrt");
  QString armd;  ///< HOST:PORT; empty: the simulated arm in process
  QString token;
  int sweeps = segmentation::SegmentationConfig{}.sampler.sweeps;
  int chains = segmentation::SegmentationConfig{}.sampler.chains;
  double alpha = segmentation::SegmentationConfig{}.sampler.concentration;
  int minPartsPerObject = segmentation::SegmentationConfig{}.minPartsPerObject;
  QString pipelineJson;  ///< every pipeline parameter (see PipelineSettings); empty: the defaults
  bool previewMoves = true;   ///< show each planned move (the arm animated along it) before executing it
  bool confirmMoves = false;  ///< with previews: wait for Execute / Skip instead of executing after one playthrough
  bool realTimeArm = true;    ///< the simulated arm moves in real time (false: as fast as it can)
  CameraChoice camera = CameraChoice::Simulated;  ///< the simulated SR300 at the arm's pose, or ROS topics
  QString rosColor = QStringLiteral("/camera/color/image_raw");
  QString rosDepth = QStringLiteral("/camera/aligned_depth_to_color/image_raw");
  QString rosInfo = QStringLiteral("/camera/color/camera_info");
  double rosDepthUnits = 0.001;  ///< m per 16UC1 unit (32FC1 is metres)
};

/// A planned move, before it is executed: the path timed as the arm will follow it.
struct MovePreviewUpdate {
  int view = 0;  ///< index of the view it moves to
  std::vector<robot::JointVector> path;
  std::vector<double> times;                  ///< s from the start, per joint sample
  std::vector<robot::JointVector> positions;  ///< the timed trajectory's samples
  QString planner;
  double planMs = 0.0;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< the view's camera pose
  [[nodiscard]] double duration() const { return times.empty() ? 0.0 : times.back(); }
  /// Joints at `t` s (clamped to the trajectory), linearly between samples.
  [[nodiscard]] robot::JointVector jointsAt(double t) const;
};

/// One captured view, ready to show.
struct ViewUpdate {
  int index = 0;
  QImage color;
  QImage depth;                                 ///< false colour, near = warm
  std::shared_ptr<const core::PointCloud> map;  ///< the registered map so far (colour)
  devices::MoveResult move;                     ///< empty stage for the first view
  int candidates = 0;
  int reachable = 0;
  SceneOverlay overlay;  ///< past frustums, this view's candidates and chosen pose, the arm, the trajectory
};

/// One Gibbs sweep of one chain (chain 0's also carry the parts coloured by the sample, every few sweeps).
struct SweepUpdate {
  int chain = 0;
  int sweep = 0;
  double logJoint = 0.0;
  int components = 0;
  std::shared_ptr<const core::PointCloud> sampleCloud;
};

struct ScanOutcome {
  std::shared_ptr<const core::PointCloud> map;      ///< filtered map, colour
  std::shared_ptr<const core::PointCloud> objects;  ///< coloured by point-estimate object
  std::shared_ptr<const core::PointCloud> entropy;  ///< coloured by part entropy (see entropyRange)
  double entropyMax = 1.0;                          ///< bits at the top of the entropy colour scale
  std::vector<segmentation::AppleEstimate> apples;
  core::PointLabels preLabels;           ///< the point estimate per map point (apple instances = apples' order + 1, entropy)
  std::vector<std::int32_t> pointPart;   ///< each map point's supervoxel, −1 none
  SceneOverlay overlay;         ///< frustums, the arm, and each apple's surface coloured by its uncertainty
  double surfaceStdMax = 0.02;  ///< m at the top of the surfaces' colour scale
  double seconds = 0.0;
  QStringList warnings;
};

/// Threading: lives on the GUI thread; start() runs the work on a std::jthread, and every signal
/// is emitted on the GUI thread (results are posted with queued calls). pause() holds the scan
/// before its next view or the segmentation; stop() ends it (the arm is stopped) and failed() /
/// stopped() follows. Destroying the session stops and joins the worker.
class ScanSession : public QObject {
  Q_OBJECT

 public:
  explicit ScanSession(std::filesystem::path datasets, QObject* parent = nullptr);
  ~ScanSession() override;

  /// Starts a scan; false (and nothing happens) when one is already running.
  bool start(const ScanSettings& settings);
  void setPaused(bool paused);
  /// Runs until the next view is captured, then pauses (starting paused-stepping when idle is the
  /// supervisor's business: start() then nextView()).
  void nextView();
  /// Answers the preview the worker waits on (ignored when none waits).
  void decidePreview(bool execute);
  void stop();
  [[nodiscard]] bool isRunning() const { return running_; }
  [[nodiscard]] bool isPaused() const;

 signals:
  void stageChanged(const QString& stage, double fraction, const QString& message);
  void pausedChanged(bool paused);
  /// A planned move waits: executed on decidePreview(true), skipped on decidePreview(false).
  void previewReady(const pomeseg::widgets::MovePreviewUpdate& preview);
  /// The arm's joints while it moves (about 25 times a second during the scan's moves).
  void armMoved(const pomeseg::robot::JointVector& joints);
  void viewCaptured(const pomeseg::widgets::ViewUpdate& view);
  void sweepDone(const pomeseg::widgets::SweepUpdate& sweep);
  void finished(const pomeseg::widgets::ScanOutcome& outcome);
  void failed(const QString& message);
  void stopped();

 private:
  void run(const ScanSettings& settings, const std::stop_token& stop);
  void waitWhilePaused(const std::stop_token& stop);
  /// After a view: pause here if nextView() asked for one view.
  void pauseIfStepping();
  [[nodiscard]] bool waitForDecision(const std::stop_token& stop);
  template <typename F>
  void post(F&& f);

  std::filesystem::path datasets_;
  std::jthread worker_;
  bool running_ = false;
  mutable std::mutex pauseMutex_;
  std::condition_variable_any pauseChanged_;
  bool paused_ = false;
  bool stepping_ = false;
  bool previewWaiting_ = false;
  std::optional<bool> decision_;  ///< the operator's answer to the waiting preview
};

/// The arm's links as thick lines at `joints` (the live arm grey, a preview's ghost in its colour).
[[nodiscard]] SceneOverlay armLinks(const robot::JointVector& joints, core::Rgb8 color = {120, 130, 145});

/// False-colour depth image (0 = no depth: black).
[[nodiscard]] QImage depthImage(const core::ImageU16& depth, double depthScale, double maxRange = 1.5);

}  // namespace pomeseg::widgets
