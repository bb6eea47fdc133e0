#include "widgets/scan/scan_session.h"

#if defined(POMESEG_HAVE_ROS)
#include "engine/rosbridge/ros_camera.h"
#endif

#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/planning/time_parameterization.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/kinematics.h"
#include "engine/robot/mount_file.h"
#include "engine/scan/active_scan.h"
#include "engine/scan/scan_segmentation.h"
#include "engine/simrig/simulated_rig.h"
#include "widgets/scan/frame_images.h"
#include "widgets/scan/scan_outcome.h"
#include "widgets/scan/scan_overlays.h"

#include <QMetaObject>

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace pomeseg::widgets {
namespace {

/// Forwards engine progress to the GUI thread, at most every 50 ms (and every stage change).
class PostingProgress final : public core::ProgressSink {
 public:
  explicit PostingProgress(ScanSession* session) : session_(session) {}
  void report(std::string_view stage, double fraction, std::string_view message) override {
    const auto now = std::chrono::steady_clock::now();
    const std::lock_guard lock(mutex_);
    if (stage == lastStage_ && now - last_ < std::chrono::milliseconds(50)) {
      return;
    }
    last_ = now;
    lastStage_ = std::string(stage);
    const QString s = QString::fromUtf8(stage.data(), static_cast<int>(stage.size()));
    const QString m = QString::fromUtf8(message.data(), static_cast<int>(message.size()));
    QMetaObject::invokeMethod(
        session_, [session = session_, s, fraction, m] { emit session->stageChanged(s, fraction, m); },
        Qt::QueuedConnection);
  }

 private:
  ScanSession* session_;
  std::mutex mutex_;
  std::string lastStage_;
  std::chrono::steady_clock::time_point last_{};
};

/// The engine yields to the GUI thread (and the renderer's threads): on Linux a thread's nice
/// value is its own, and the threads it starts inherit it.
void lowerThisThreadsPriority() {
#ifdef __linux__
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
#endif
}

}  // namespace

robot::JointVector MovePreviewUpdate::jointsAt(double t) const {
  if (positions.empty()) {
    return path.empty() ? robot::JointVector::Zero() : path.front();
  }
  const auto after = std::upper_bound(times.begin(), times.end(), t);
  if (after == times.begin()) {
    return positions.front();
  }
  if (after == times.end()) {
    return positions.back();
  }
  const auto k = static_cast<std::size_t>(after - times.begin());
  const double span = times[k] - times[k - 1];
  const double f = span > 0.0 ? (t - times[k - 1]) / span : 1.0;
  return positions[k - 1] + f * (positions[k] - positions[k - 1]);
}

ScanSession::ScanSession(std::filesystem::path datasets, QObject* parent)
    : QObject(parent), datasets_(std::move(datasets)) {}

ScanSession::~ScanSession() {
  stop();
}

template <typename F>
void ScanSession::post(F&& f) {
  QMetaObject::invokeMethod(this, std::forward<F>(f), Qt::QueuedConnection);
}

bool ScanSession::start(const ScanSettings& settings) {
  if (running_) {
    return false;
  }
  if (worker_.joinable()) {
    worker_.join();
  }
  running_ = true;
  {
    const std::lock_guard lock(pauseMutex_);
    paused_ = false;
  }
  worker_ = std::jthread([this, settings](const std::stop_token& stop) { run(settings, stop); });
  return true;
}

void ScanSession::setPaused(bool paused) {
  {
    const std::lock_guard lock(pauseMutex_);
    paused_ = paused;
  }
  pauseChanged_.notify_all();
}

bool ScanSession::isPaused() const {
  const std::lock_guard lock(pauseMutex_);
  return paused_;
}

void ScanSession::nextView() {
  {
    const std::lock_guard lock(pauseMutex_);
    stepping_ = true;
    paused_ = false;
  }
  pauseChanged_.notify_all();
  emit pausedChanged(false);
}

void ScanSession::decidePreview(bool execute) {
  {
    const std::lock_guard lock(pauseMutex_);
    if (!previewWaiting_) {
      return;
    }
    decision_ = execute;
  }
  pauseChanged_.notify_all();
}

void ScanSession::stop() {
  if (worker_.joinable()) {
    worker_.request_stop();
    pauseChanged_.notify_all();
  }
}

void ScanSession::waitWhilePaused(const std::stop_token& stop) {
  std::unique_lock lock(pauseMutex_);
  pauseChanged_.wait(lock, stop, [this] { return !paused_; });
}

void ScanSession::pauseIfStepping() {
  {
    const std::lock_guard lock(pauseMutex_);
    if (!stepping_) {
      return;
    }
    stepping_ = false;
    paused_ = true;
  }
  post([this] { emit pausedChanged(true); });
}

bool ScanSession::waitForDecision(const std::stop_token& stop) {
  std::unique_lock lock(pauseMutex_);
  pauseChanged_.wait(lock, stop, [this] { return decision_.has_value(); });
  const bool execute = decision_.value_or(false);
  decision_.reset();
  previewWaiting_ = false;
  return execute;
}

namespace {

/// A camera whose last frame is kept as images, for the view update that follows each capture.
class ObservedCamera final : public devices::CameraSource {
 public:
  /// `farEnd`: m at the far end of the depth images' false colour.
  ObservedCamera(devices::CameraSource& inner, double farEnd)
      : depthFar(farEnd), inner_(inner), depthScale_(inner.intrinsics().depthScale) {}
  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const override { return inner_.intrinsics(); }
  [[nodiscard]] std::optional<core::RgbdFrame> grab(const std::stop_token& stop) override {
    auto frame = inner_.grab(stop);
    if (frame) {
      lastColor = colorImage(frame->color);
      lastDepth = depthImage(frame->depth, depthScale_, depthFar);
    }
    return frame;
  }
  [[nodiscard]] std::string describe() const override { return inner_.describe(); }
  QImage lastColor;
  QImage lastDepth;
  const double depthFar;

 private:
  devices::CameraSource& inner_;
  double depthScale_;
};

/// The camera on ROS topics the settings name; a build without ROS refuses with a clear line.
std::unique_ptr<devices::CameraSource> rosCamera([[maybe_unused]] const ScanSettings& settings,
                                                 [[maybe_unused]] const robot::CameraMount& mount) {
#if defined(POMESEG_HAVE_ROS)
  rosbridge::RosCameraOptions ros;
  ros.mount = mount;
  ros.colorTopic = settings.rosColor.toStdString();
  ros.depthTopic = settings.rosDepth.toStdString();
  ros.infoTopic = settings.rosInfo.toStdString();
  ros.depthUnits = settings.rosDepthUnits;
  return std::make_unique<rosbridge::RosCamera>(ros);
#else
  throw core::InputError("camera", "this pomeseg was built without ROS: the ROS camera is not available");
#endif
}

}  // namespace

/// One scan on the worker thread, in the order run() calls the steps: open the rig, watch the arm, open the camera,
/// scan the views, make the map, segment it, make the outcome. Each step posts what it has to the GUI thread and
/// honours the stop token; errors are exceptions (core::InputError, core::Cancelled) that ScanSession::run reports.
///
/// Threading: lives on the session's worker; touches the session only through its pause / preview state (under its
/// mutex) and queued signals.
class ScanRun {
 public:
  ScanRun(ScanSession& session, const ScanSettings& settings, const std::stop_token& stop,
          const core::Progress& progress)
      : session_(session), settings_(settings), stop_(stop), progress_(progress) {}

  ScanOutcome run(const std::filesystem::path& datasets) {
    const auto started = std::chrono::steady_clock::now();
    const scan::RunConfig config = runConfigOf(settings_);
    mount_ = settings_.mountFile.isEmpty() ? robot::CameraMount{}
                                           : robot::readMountFile(settings_.mountFile.toStdString()).mount;
    simrig::SimulatedRig rig = openRig(datasets);
    std::jthread armMonitor = watchArm(rig);
    const std::stop_callback halt(stop_, [arm = rig.arm.get()] {
      try {
        arm->stop();
      } catch (const core::InputError&) {
      }
    });
    std::unique_ptr<devices::CameraSource> ros =
        settings_.camera == CameraChoice::Ros ? rosCamera(settings_, mount_) : nullptr;
    // The depth's colour scale reaches the camera's working range (1.5 m at least), in half metres.
    const double depthFar = std::max(1.5, std::ceil(2.0 * config.pipeline.rangeMax) / 2.0);
    ObservedCamera camera(ros ? *ros : static_cast<devices::CameraSource&>(*rig.camera), depthFar);
    scan::ActiveScanResult active = scanViews(camera, *rig.arm, config);
    armMonitor.request_stop();
    session_.waitWhilePaused(stop_);
    const perception::PipelineResult map = makeMap(active.pipeline);
    const segmentation::SegmentationResult segmentation = segment(map, config, active.posterior);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return makeScanOutcome(map, segmentation, cameras_, active.warnings, seconds);
  }

 private:
  /// The simulated orchard of the preset with the arm in process or behind pomeseg-armd.
  simrig::SimulatedRig openRig(const std::filesystem::path& datasets) const {
    simrig::RigOptions options;
    options.preset = settings_.preset.toStdString();
    options.seed = settings_.seed;
    options.armd = settings_.armd.toStdString();
    options.token = settings_.token.toStdString();
    options.realTimeFactor = settings_.realTimeArm ? 1.0 : 0.0;
    options.mount = mount_;
    return simrig::makeSimulatedRig(options, datasets);
  }

  /// The arm's joints reach the view while it moves (also through armd, on a second connection), about 25 a second.
  std::jthread watchArm(const simrig::SimulatedRig& rig) {
    return std::jthread([this, live = rig.liveJoints](const std::stop_token& monitorStop) {
      lowerThisThreadsPriority();
      std::optional<robot::JointVector> last;
      while (!monitorStop.stop_requested()) {
        const std::optional<robot::JointVector> q = live ? live() : std::nullopt;
        if (q && (!last || (*q - *last).cwiseAbs().maxCoeff() > 1e-4)) {
          last = q;
          post([s = &session_, joints = *q] { emit s->armMoved(joints); });
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
      }
    });
  }

  /// The active scan: each view captured is posted (images, map so far, candidates, frustums); pauses between views.
  scan::ActiveScanResult scanViews(ObservedCamera& camera, devices::ArmController& arm, const scan::RunConfig& config) {
    scan::ActiveScanOptions options;
    options.views = settings_.views;
    options.selection = settings_.selection;
    options.planner = settings_.planner.toStdString();
    options.sphere.seed = settings_.seed;
    options.keepFrames = true;
    options.pipeline = config.pipeline;
    options.mount = mount_;
    // The posterior streams from view to view and the final segmentation continues it (the sampler never restarts).
    options.interim = scan::interimConfig(config.segmentation);
    options.streamPosterior = true;
    if (settings_.previewMoves) {
      options.preview = [this](const scan::MovePreview& preview) { return previewMove(preview); };
    }
    return scan::runActiveScan(camera, arm, options, progress_.subStage("scan", 0.0, 0.6), stop_,
                               [&](const scan::ActiveView& view, const perception::ScanPipeline& pipeline) {
                                 reportView(view, pipeline, camera);
                                 session_.pauseIfStepping();
                                 session_.waitWhilePaused(stop_);
                                 core::throwIfStopRequested(stop_);
                               });
  }

  /// Shows a planned move (timed as the arm will follow it) and waits for the operator's or the supervisor's answer.
  scan::PreviewDecision previewMove(const scan::MovePreview& preview) {
    MovePreviewUpdate update;
    update.view = preview.view;
    update.path = preview.planned->path;
    update.planner = QString::fromStdString(preview.planned->planner);
    update.planMs = preview.planned->planMs;
    update.target = preview.target;
    planning::TimeParameterizationOptions timing;
    timing.velocityScale = preview.speedScale;
    timing.accelerationScale = preview.speedScale;
    const robot::JointTrajectory trajectory = planning::timeParameterize(robot::SawyerModel{}, update.path, timing);
    for (const auto& point : trajectory.points) {
      update.times.push_back(point.time);
      update.positions.push_back(point.positions);
    }
    {
      const std::lock_guard lock(session_.pauseMutex_);
      session_.previewWaiting_ = true;
      session_.decision_.reset();
    }
    post([s = &session_, update] { emit s->previewReady(update); });
    const bool execute = session_.waitForDecision(stop_);
    core::throwIfStopRequested(stop_);
    return execute ? scan::PreviewDecision::Execute : scan::PreviewDecision::Skip;
  }

  void reportView(const scan::ActiveView& view, const perception::ScanPipeline& pipeline,
                  const ObservedCamera& camera) {
    ViewUpdate update;
    update.index = view.index;
    update.move = view.move;
    update.candidates = view.candidates;
    update.reachable = view.reachable;
    update.posteriorMs = view.posteriorMs;
    update.posteriorContinued = view.posteriorContinued;
    update.color = camera.lastColor;
    update.depth = camera.lastDepth;
    update.depthFar = camera.depthFar;
    update.map = std::make_shared<const core::PointCloud>(pipeline.snapshotMap());
    cameras_.push_back(view.camera);
    update.overlay = viewsOverlay(cameras_, view.move.path);
    for (std::size_t c = 0; c < view.candidateList.size(); ++c) {
      const auto& candidate = view.candidateList[c];
      const core::Rgb8 color = candidate.reachable ? core::Rgb8{60, 200, 90} : core::Rgb8{220, 60, 50};
      update.overlay.markers.push_back({candidate.camera.translation().cast<float>(), color});
      addFrustum(update.overlay, candidate.camera, color, 0.035);  // a small glyph: where it would look
      if (static_cast<int>(c) == view.chosen) {
        addFrustum(update.overlay, candidate.camera, {255, 210, 0}, 0.16);
      }
    }
    post([s = &session_, update] { emit s->viewCaptured(update); });
  }

  /// The finished map (outliers, colour filter, supervoxels), shown on its own before the sampler starts.
  perception::PipelineResult makeMap(perception::ScanPipeline& pipeline) {
    perception::PipelineResult map = pipeline.finish(progress_.subStage("map", 0.6, 0.65), stop_);
    ViewUpdate mapOnly;
    mapOnly.index = -1;
    mapOnly.map = std::make_shared<const core::PointCloud>(map.map);
    post([s = &session_, mapOnly] { emit s->viewCaptured(mapOnly); });
    return map;
  }

  /// The sampler over the map's parts, continuing the scan's streamed posterior; every sweep is posted (chain 0's with
  /// the parts coloured by its sample).
  segmentation::SegmentationResult segment(const perception::PipelineResult& map, const scan::RunConfig& config,
                                           const std::optional<segmentation::SegmentationResult>& streamed) {
    const auto& pointPart = map.parts.pointPart;
    const std::size_t parts = map.parts.parts.size();
    const segmentation::SampleSink sampleSink = [&](const segmentation::Sample& s) {
      SweepUpdate u;
      u.chain = s.chain;
      u.sweep = s.sweep;
      u.logJoint = s.logJoint;
      u.components = s.components;
      u.burnIn = config.segmentation.sampler.burnIn;
      if (s.chain == 0 && s.sweep % 4 == 0) {
        std::vector<core::Rgb8> colors(parts);
        for (std::size_t p = 0; p < parts; ++p) {
          colors[p] = core::categoricalColor(p < s.assignment.size() ? s.assignment[p] : -1);
        }
        u.sampleCloud = colouredByPart(map.map, pointPart, colors);
      }
      post([session = &session_, u] { emit session->sweepDone(u); });
    };
    return scan::segmentScan(map, config.segmentation, streamed, progress_.subStage("segment", 0.65, 1.0), stop_,
                             sampleSink);
  }

  template <typename F>
  void post(F&& f) {
    session_.post(std::forward<F>(f));
  }

  ScanSession& session_;
  const ScanSettings& settings_;
  robot::CameraMount mount_;  ///< the Scan dock's mount file, read when the run starts
  const std::stop_token& stop_;
  const core::Progress& progress_;
  std::vector<core::Pose> cameras_;  ///< every captured view's camera, for the frustums
};

void ScanSession::run(const ScanSettings& settings, const std::stop_token& stop) {
  lowerThisThreadsPriority();
  PostingProgress sink(this);
  const core::Progress progress(sink, "scan");
  const auto report = [this](auto signal) {
    post([this, signal] {
      running_ = false;
      signal();
    });
  };
  try {
    ScanOutcome outcome = ScanRun(*this, settings, stop, progress).run(datasets_);
    report([this, outcome = std::move(outcome)] { emit finished(outcome); });
  } catch (const core::Cancelled&) {
    report([this] { emit stopped(); });
  } catch (const core::InputError& e) {
    report([this, message = QString::fromStdString(e.what())] { emit failed(message); });
  } catch (const std::exception& e) {
    report([this, message = QStringLiteral("internal error: ") + QString::fromStdString(e.what())] {
      emit failed(message);
    });
  }
}

}  // namespace pomeseg::widgets
