#include "widgets/scan/scan_session.h"

#include "engine/annotation/run_labels.h"
#if defined(POMESEG_HAVE_ROS)
#include "engine/rosbridge/ros_camera.h"
#endif

#include "widgets/scan/pipeline_settings.h"

#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/planning/time_parameterization.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/kinematics.h"
#include "engine/scan/active_scan.h"
#include "engine/simrig/simulated_rig.h"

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

QImage colorImage(const core::ImageRgb8& image) {
  if (image.empty() || image.channels != 3) {
    return {};
  }
  QImage out(image.width, image.height, QImage::Format_RGB888);
  for (int v = 0; v < image.height; ++v) {
    std::copy_n(&image.data[image.index(0, v)], static_cast<std::size_t>(image.width) * 3, out.scanLine(v));
  }
  return out;
}

/// A copy of `map` coloured per point by `colorOf(part)` (points outside parts are dark grey).
template <typename ColorOf>
std::shared_ptr<const core::PointCloud> colouredByPart(const core::PointCloud& map,
                                                       const std::vector<std::int32_t>& pointPart, ColorOf colorOf) {
  auto out = std::make_shared<core::PointCloud>();
  out->points = map.points;
  out->colors.resize(map.points.size(), core::Rgb8{70, 70, 70});
  for (std::size_t i = 0; i < map.points.size() && i < pointPart.size(); ++i) {
    if (pointPart[i] >= 0) {
      out->colors[i] = colorOf(static_cast<std::size_t>(pointPart[i]));
    }
  }
  return out;
}

/// Camera frustums of the past views and the camera's path along `path` (the arm itself is drawn
/// live, in the view's arm overlay).
SceneOverlay viewsOverlay(const std::vector<core::Pose>& cameras, const std::vector<robot::JointVector>& path) {
  SceneOverlay o;
  for (const auto& c : cameras) {
    addFrustum(o, c, {235, 235, 235});
  }
  const robot::SawyerModel model;
  const robot::CameraMount mount;
  for (std::size_t i = 1; i < path.size(); ++i) {
    o.lines.push_back({robot::cameraPose(model, path[i - 1], mount).translation().cast<float>(),
                       robot::cameraPose(model, path[i], mount).translation().cast<float>(),
                       {0, 200, 230}});
  }
  return o;
}

/// The engine yields to the GUI thread (and the renderer's threads): on Linux a thread's nice
/// value is its own, and the threads it starts inherit it.
void lowerThisThreadsPriority() {
#ifdef __linux__
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
#endif
}

}  // namespace

SceneOverlay armLinks(const robot::JointVector& joints, core::Rgb8 color) {
  SceneOverlay o;
  const robot::SawyerModel model;
  const robot::ChainFrames frames = robot::forwardKinematics(model, joints);
  Eigen::Vector3f previous = Eigen::Vector3f::Zero();
  for (const auto& link : frames.links) {
    const Eigen::Vector3f p = link.translation().cast<float>();
    o.thickLines.push_back({previous, p, color});
    previous = p;
  }
  o.thickLines.push_back({previous, frames.hand.translation().cast<float>(), color});
  return o;
}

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

const char* cameraChoiceName(CameraChoice camera) { return camera == CameraChoice::Ros ? "ros" : "sim"; }

std::optional<CameraChoice> cameraChoiceFromName(const QString& name) {
  if (name == QLatin1String("sim")) {
    return CameraChoice::Simulated;
  }
  if (name == QLatin1String("ros")) {
    return CameraChoice::Ros;
  }
  return std::nullopt;
}

QImage depthImage(const core::ImageU16& depth, double depthScale, double maxRange) {
  if (depth.empty()) {
    return {};
  }
  QImage out(depth.width, depth.height, QImage::Format_RGB888);
  for (int v = 0; v < depth.height; ++v) {
    uchar* line = out.scanLine(v);
    for (int u = 0; u < depth.width; ++u) {
      const std::uint16_t raw = depth.at(u, v);
      core::Rgb8 c{0, 0, 0};
      if (raw != 0) {
        c = core::viridis(1.0 - std::min(1.0, raw * depthScale / maxRange));
      }
      line[3 * u] = c.r;
      line[3 * u + 1] = c.g;
      line[3 * u + 2] = c.b;
    }
  }
  return out;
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

void ScanSession::run(const ScanSettings& settings, const std::stop_token& stop) {
  lowerThisThreadsPriority();
  PostingProgress sink(this);
  const core::Progress progress(sink, "scan");
  const auto started = std::chrono::steady_clock::now();
  try {
    PipelineSettings pipelineSettings;
    if (!settings.pipelineJson.isEmpty()) {
      QString error;
      const auto parsed = parsePipelineSettings(settings.pipelineJson, error);
      if (!parsed) {
        throw core::InputError("pipeline settings", error.toStdString());
      }
      pipelineSettings = *parsed;
    }
    simrig::RigOptions rigOptions;
    rigOptions.preset = settings.preset.toStdString();
    rigOptions.seed = settings.seed;
    rigOptions.armd = settings.armd.toStdString();
    rigOptions.token = settings.token.toStdString();
    rigOptions.realTimeFactor = settings.realTimeArm ? 1.0 : 0.0;
    simrig::SimulatedRig rig = simrig::makeSimulatedRig(rigOptions, datasets_);
    // The arm's joints reach the view while it moves (also through armd, on a second connection).
    std::jthread armMonitor([this, live = rig.liveJoints](const std::stop_token& monitorStop) {
      lowerThisThreadsPriority();
      std::optional<robot::JointVector> last;
      while (!monitorStop.stop_requested()) {
        const std::optional<robot::JointVector> q = live ? live() : std::nullopt;
        if (q && (!last || (*q - *last).cwiseAbs().maxCoeff() > 1e-4)) {
          last = q;
          post([this, joints = *q] { emit armMoved(joints); });
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
      }
    });
    const std::stop_callback halt(stop, [arm = rig.arm.get()] {
      try {
        arm->stop();
      } catch (const core::InputError&) {
      }
    });
    scan::ActiveScanOptions options;
    options.views = settings.views;
    options.selection = settings.selection;
    options.planner = settings.planner.toStdString();
    options.sphere.seed = settings.seed;
    options.keepFrames = true;
    options.pipeline = pipelineSettings.pipeline;
    if (settings.previewMoves) {
      options.preview = [this, &stop](const scan::MovePreview& preview) {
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
          const std::lock_guard lock(pauseMutex_);
          previewWaiting_ = true;
          decision_.reset();
        }
        post([this, update] { emit previewReady(update); });
        const bool execute = waitForDecision(stop);
        core::throwIfStopRequested(stop);
        return execute ? scan::PreviewDecision::Execute : scan::PreviewDecision::Skip;
      };
    }
    // The frames: the simulated SR300 where the arm is, or a camera on ROS topics.
    std::unique_ptr<devices::CameraSource> rosCamera;
    if (settings.camera == CameraChoice::Ros) {
#if defined(POMESEG_HAVE_ROS)
      rosbridge::RosCameraOptions ros;
      ros.colorTopic = settings.rosColor.toStdString();
      ros.depthTopic = settings.rosDepth.toStdString();
      ros.infoTopic = settings.rosInfo.toStdString();
      ros.depthUnits = settings.rosDepthUnits;
      rosCamera = std::make_unique<rosbridge::RosCamera>(ros);
#else
      throw core::InputError("camera", "this pomeseg was built without ROS: the ROS camera is not available");
#endif
    }
    devices::CameraSource& source = rosCamera ? *rosCamera : static_cast<devices::CameraSource&>(*rig.camera);
    const double depthScale = source.intrinsics().depthScale;
    // The camera's frames are kept (as images) for the view update that follows each capture.
    class ObservedCamera final : public devices::CameraSource {
     public:
      ObservedCamera(devices::CameraSource& inner, double depthScale) : inner_(inner), depthScale_(depthScale) {}
      [[nodiscard]] const core::CameraIntrinsics& intrinsics() const override { return inner_.intrinsics(); }
      [[nodiscard]] std::optional<core::RgbdFrame> grab(const std::stop_token& s) override {
        auto frame = inner_.grab(s);
        if (frame) {
          lastColor = colorImage(frame->color);
          lastDepth = depthImage(frame->depth, depthScale_);
        }
        return frame;
      }
      [[nodiscard]] std::string describe() const override { return inner_.describe(); }
      QImage lastColor;
      QImage lastDepth;

     private:
      devices::CameraSource& inner_;
      double depthScale_;
    };
    ObservedCamera camera(source, depthScale);
    std::vector<core::Pose> cameras;
    scan::ActiveScanResult active = scan::runActiveScan(
        camera, *rig.arm, options, progress.subStage("scan", 0.0, 0.6), stop,
        [&](const scan::ActiveView& view, const perception::ScanPipeline& pipeline) {
          ViewUpdate update;
          update.index = view.index;
          update.move = view.move;
          update.candidates = view.candidates;
          update.reachable = view.reachable;
          update.color = camera.lastColor;
          update.depth = camera.lastDepth;
          update.map = std::make_shared<const core::PointCloud>(pipeline.snapshotMap());
          cameras.push_back(view.camera);
          update.overlay = viewsOverlay(cameras, view.move.path);
          for (std::size_t c = 0; c < view.candidateList.size(); ++c) {
            const auto& candidate = view.candidateList[c];
            update.overlay.markers.push_back({candidate.camera.translation().cast<float>(),
                                              candidate.reachable ? core::Rgb8{60, 200, 90} : core::Rgb8{220, 60, 50}});
            if (static_cast<int>(c) == view.chosen) {
              addFrustum(update.overlay, candidate.camera, {255, 210, 0}, 0.16);
            }
          }
          post([this, update] { emit viewCaptured(update); });
          pauseIfStepping();
          waitWhilePaused(stop);
          core::throwIfStopRequested(stop);
        });
    armMonitor.request_stop();
    waitWhilePaused(stop);
    const perception::PipelineResult r = active.pipeline.finish(progress.subStage("map", 0.6, 0.65), stop);
    {
      auto map = std::make_shared<const core::PointCloud>(r.map);
      ViewUpdate mapOnly;
      mapOnly.index = -1;
      mapOnly.map = map;
      post([this, mapOnly] { emit viewCaptured(mapOnly); });
    }
    segmentation::SegmentationConfig config = pipelineSettings.segmentation;
    config.sampler.sweeps = settings.sweeps;
    config.sampler.burnIn = std::min(config.sampler.burnIn, settings.sweeps / 3);
    config.sampler.chains = settings.chains;
    config.sampler.concentration = settings.alpha;
    config.sampler.seed = settings.seed;
    config.minPartsPerObject = settings.minPartsPerObject;
    const segmentation::SensorViewpoints viewpoints = scan::sensorViewpoints(r);
    const auto& pointPart = r.parts.pointPart;
    const segmentation::SampleSink sampleSink = [&](const segmentation::Sample& s) {
      SweepUpdate u;
      u.chain = s.chain;
      u.sweep = s.sweep;
      u.logJoint = s.logJoint;
      u.components = s.components;
      if (s.chain == 0 && s.sweep % 4 == 0) {
        u.sampleCloud = colouredByPart(r.map, pointPart, [&](std::size_t part) {
          return core::categoricalColor(part < s.assignment.size() ? s.assignment[part] : -1);
        });
      }
      post([this, u] { emit sweepDone(u); });
    };
    const segmentation::SegmentationResult seg = segmentation::segmentParts(
        r.parts, r.map, viewpoints, config, progress.subStage("segment", 0.65, 1.0), stop, sampleSink);
    ScanOutcome outcome;
    outcome.map = std::make_shared<const core::PointCloud>(r.map);
    const auto& object = seg.posterior.object;
    outcome.objects = colouredByPart(
        r.map, pointPart, [&](std::size_t part) { return core::categoricalColor(part < object.size() ? object[part] : -1); });
    const auto& entropy = seg.posterior.entropy;
    double top = 0.0;
    for (const double e : entropy) {
      top = std::max(top, e);
    }
    outcome.entropyMax = std::max(0.05, std::ceil(top * 100.0) / 100.0);  // the scale ends at the largest entropy
    outcome.entropy = colouredByPart(r.map, pointPart, [&](std::size_t part) {
      return core::viridis(part < entropy.size() ? entropy[part] / outcome.entropyMax : 0.0);
    });
    outcome.apples = seg.apples;
    {
      std::vector<int> partApple(r.parts.parts.size(), -1);
      for (std::size_t a = 0; a < seg.apples.size(); ++a) {
        for (const std::uint32_t part : seg.apples[a].partIds) {
          if (part < partApple.size()) {
            partApple[part] = seg.apples[a].id;
          }
        }
      }
      const std::vector<float> partEntropy(entropy.begin(), entropy.end());
      outcome.preLabels = annotation::labelsFromParts(pointPart, partApple, partEntropy, core::ClassTable::standard());
      outcome.pointPart = pointPart;
    }
    outcome.overlay = viewsOverlay(cameras, {});
    for (const auto& surface : seg.surfaces) {
      SceneOverlay::Mesh mesh;
      mesh.vertices = surface.vertices;
      mesh.faces = surface.faces;
      for (const float sd : surface.stddev) {
        mesh.colors.push_back(core::viridis(sd / outcome.surfaceStdMax));
      }
      outcome.overlay.meshes.push_back(std::move(mesh));
    }
    for (const auto& w : active.warnings) {
      outcome.warnings << QString::fromStdString(w);
    }
    for (const auto& w : seg.warnings) {
      outcome.warnings << QString::fromStdString(w);
    }
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    post([this, outcome] {
      running_ = false;
      emit finished(outcome);
    });
  } catch (const core::Cancelled&) {
    post([this] {
      running_ = false;
      emit stopped();
    });
  } catch (const core::InputError& e) {
    const QString message = QString::fromStdString(e.what());
    post([this, message] {
      running_ = false;
      emit failed(message);
    });
  } catch (const std::exception& e) {
    const QString message = QStringLiteral("internal error: ") + QString::fromStdString(e.what());
    post([this, message] {
      running_ = false;
      emit failed(message);
    });
  }
}

}  // namespace pomeseg::widgets
