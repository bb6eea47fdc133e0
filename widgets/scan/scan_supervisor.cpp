#include "widgets/scan/scan_supervisor.h"

#include "engine/robot/kinematics.h"
#include "widgets/scan/pipeline_settings.h"
#include "widgets/scan/scan_outcome.h"
#include "widgets/scan/scan_overlays.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/view/wheel_guard.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>

#include <nlohmann/json.hpp>

#include <cmath>

namespace pomeseg::widgets {

ScanSupervisor::ScanSupervisor(QMainWindow* window, PointCloudView* view, const std::filesystem::path& datasets,
                               QMenu* viewMenu)
    : QObject(window), window_(window), view_(view), viewMenu_(viewMenu) {
  session_ = new ScanSession(datasets, this);
  auto* control = new QWidget(window);
  auto* layout = new QVBoxLayout(control);
  panel_ = new ScanPanel(control);
  panel_->setObjectName(QStringLiteral("ScanPanel"));
  colorBar_ = new ColorBar(control);
  colorBar_->setObjectName(QStringLiteral("ColorBar"));
  colorBar_->hide();
  surfaceBar_ = new ColorBar(control);
  surfaceBar_->setObjectName(QStringLiteral("SurfaceColorBar"));
  surfaceBar_->hide();
  layout->addWidget(panel_);
  layout->addWidget(colorBar_);
  layout->addWidget(surfaceBar_);
  planners_ = new PlannerTable(window);
  planners_->setObjectName(QStringLiteral("PlannerTable"));
  apples_ = new ApplesTable(window);
  apples_->setObjectName(QStringLiteral("ApplesTable"));
  camera_ = new CameraPanel(window);
  camera_->setObjectName(QStringLiteral("CameraPanel"));
  chainPlot_ = new ChainPlot(window);
  chainPlot_->setObjectName(QStringLiteral("ChainPlot"));
  // The controls scroll, so that the window can be small.
  auto* scroll = new QScrollArea(window);
  scroll->setWidget(control);
  guardWheel(control);  // the wheel scrolls the dock; it edits a field only once clicked
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  addDock(tr("Scan"), QStringLiteral("ScanDock"), scroll, Qt::LeftDockWidgetArea);
  addDock(tr("Camera"), QStringLiteral("CameraDock"), camera_, Qt::LeftDockWidgetArea);
  addDock(tr("Sampler"), QStringLiteral("SamplerDock"), chainPlot_, Qt::RightDockWidgetArea);
  addDock(tr("Apples"), QStringLiteral("ApplesDock"), apples_, Qt::RightDockWidgetArea);
  addDock(tr("Planners"), QStringLiteral("PlannersDock"), planners_, Qt::BottomDockWidgetArea);

  connect(panel_, &ScanPanel::startRequested, this, [this](const ScanSettings& s) { (void)start(s); });
  // F5 starts a scan from anywhere in the window while the Scan dock is open, scrolled out of sight or not.
  panel_->startButton()->setShortcut(QKeySequence(Qt::Key_F5));
  panel_->startButton()->setToolTip(tr("Start a scan with these settings (F5)"));
  connect(panel_, &ScanPanel::pauseToggled, session_, &ScanSession::setPaused);
  connect(panel_, &ScanPanel::stopRequested, this, &ScanSupervisor::stop);
  connect(panel_, &ScanPanel::nextViewRequested, this, &ScanSupervisor::nextView);
  connect(panel_, &ScanPanel::previewDecided, this, &ScanSupervisor::decidePreview);
  connect(session_, &ScanSession::pausedChanged, panel_, &ScanPanel::setPaused);
  connect(session_, &ScanSession::previewReady, this, &ScanSupervisor::onPreview);
  connect(session_, &ScanSession::armMoved, this, [this](const robot::JointVector& joints) {
    liveJoints_ = joints;
    if (!previewTimer_->isActive()) {
      drawArm();  // while previewing, the animation tick draws
    }
  });
  previewTimer_ = new QTimer(this);
  previewTimer_->setInterval(33);
  connect(previewTimer_, &QTimer::timeout, this, [this] {
    if (!preview_) {
      previewTimer_->stop();
      return;
    }
    // One playthrough in real time; then the move executes, unless the operator is to confirm it
    // (the preview loops until Execute or Skip).
    const double t = static_cast<double>(previewClock_.elapsed()) / 1000.0;
    if (!previewWaitsForOperator_ && t > preview_->duration() + 0.25) {
      decidePreview(true);
      return;
    }
    drawArm();
  });
  connect(panel_, &ScanPanel::displayChanged, this, &ScanSupervisor::show);
  // Height or uniform colour (keys 2 / 3) recolours the map: a sample's, the objects' or the entropy's colours are no
  // longer what the view shows, so the Show box says Map.
  connect(view_, &PointCloudView::colorModeChanged, this, [this](ColorMode mode) {
    if (mode != ColorMode::Rgb && panel_->display() != ScanDisplay::Map) {
      panel_->setDisplay(ScanDisplay::Map);
    }
  });
  connect(panel_, &ScanPanel::pipelineSettingsRequested, this, [this] {
    PipelineSettingsDialog dialog(panel_->settings().pipelineJson, window_);
    if (dialog.exec() == QDialog::Accepted) {
      panel_->setPipelineJson(dialog.json());
      emit logLine(tr("Pipeline settings changed; the next scan uses them"));
    }
  });
  connect(apples_, &ApplesTable::appleSelected, this, [this](const Eigen::Vector3d& centre, double radius) {
    CameraPose pose;
    pose.focalPoint = centre;
    // Far enough to show the apple among its neighbours (about 30 cm of canopy round it), not filling the view.
    pose.position = centre + Eigen::Vector3d(-1.0, 0.0, 0.25).normalized() * std::max(0.5, 12.0 * radius);
    pose.viewUp = Eigen::Vector3d::UnitZ();
    view_->setCameraPose(pose);
  });
  connect(session_, &ScanSession::stageChanged, panel_, &ScanPanel::setStage);
  connect(session_, &ScanSession::viewCaptured, this, &ScanSupervisor::onView);
  connect(session_, &ScanSession::sweepDone, this, &ScanSupervisor::onSweep);
  connect(session_, &ScanSession::finished, this, &ScanSupervisor::onFinished);
  connect(session_, &ScanSession::failed, this, [this](const QString& message) {
    endPreview();
    panel_->setRunning(false);
    panel_->setStatus(tr("Scan failed: %1. Check the arm connection and start again.").arg(message), true);
    window_->statusBar()->showMessage(tr("Scan failed: %1").arg(message), 15000);
    emit logLine(tr("Scan failed: %1").arg(message));
    emit scanFailed(message);
  });
  connect(session_, &ScanSession::stopped, this, [this] {
    endPreview();
    panel_->setRunning(false);
    panel_->setStatus(tr("Stopped; the arm was halted. Start again to rescan."));
    emit logLine(tr("Scan stopped"));
    emit scanFailed(tr("stopped"));
  });
}

QDockWidget* ScanSupervisor::addDock(const QString& title, const QString& name, QWidget* widget,
                                     Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, window_);
  dock->setObjectName(name);
  dock->setWidget(widget);
  window_->addDockWidget(area, dock);
  if (viewMenu_ != nullptr) {
    viewMenu_->addAction(dock->toggleViewAction());
  }
  docks_ << dock;
  return dock;
}

bool ScanSupervisor::start(const ScanSettings& settings) {
  if (session_->isRunning() || (startGuard_ && !startGuard_())) {
    return false;
  }
  if (!session_->start(settings)) {
    return false;
  }
  panel_->setSettings(settings);
  panel_->setRunning(true);
  planners_->clear();
  chainPlot_->clear();
  chainPlot_->setBurnIn(0);  // the sweeps bring this run's
  apples_->setApples({});
  outcome_ = {};
  endPreview();
  surfaceBar_->hide();
  colorBar_->hide();
  view_->setScalarBar(std::nullopt);
  view_->setContext(nullptr);
  view_->forgetCameraMoves();  // the view follows the scan until the operator moves it
  sample_.reset();
  shownOnce_ = false;
  emit logLine(tr("Scan started: %1, %2 views, %3 next view, planner %4, arm %5")
                   .arg(settings.preset)
                   .arg(settings.views)
                   .arg(QString::fromLatin1(planning::viewSelectionName(settings.selection)), settings.planner,
                        settings.armd.isEmpty() ? tr("simulated (in process)") : settings.armd));
  return true;
}

void ScanSupervisor::stop() {
  session_->stop();
}

void ScanSupervisor::nextView(const ScanSettings& settings) {
  if (!session_->isRunning() && !start(settings)) {
    return;
  }
  session_->nextView();
  emit logLine(tr("Next view: the scan pauses after the next capture"));
}

void ScanSupervisor::onPreview(const MovePreviewUpdate& preview) {
  preview_ = preview;
  previewWaitsForOperator_ = panel_->settings().confirmMoves;
  const QString what = tr("Move to view %1: %2, planned in %3 s, %4 s of motion.")
                           .arg(preview.view + 1)
                           .arg(preview.planner)
                           .arg(preview.planMs / 1000.0, 0, 'f', 2)
                           .arg(preview.duration(), 0, 'f', 1);
  panel_->setPreview(what + (previewWaitsForOperator_ ? tr(" Execute (Ctrl+Return) or Skip (Ctrl+K)?")
                                                      : tr(" Previewing; Skip or Stop (Esc) to interrupt.")),
                     previewWaitsForOperator_);
  previewClock_.start();
  previewTimer_->start();
  drawArm();
}

void ScanSupervisor::decidePreview(bool execute) {
  if (!preview_) {
    return;
  }
  emit logLine(execute ? tr("Move to view %1 executed").arg(preview_->view + 1)
                       : tr("Move to view %1 skipped; the next best viewpoint is planned").arg(preview_->view + 1));
  endPreview();
  session_->decidePreview(execute);
}

void ScanSupervisor::endPreview() {
  preview_.reset();
  previewTimer_->stop();
  panel_->setPreview({});
  drawArm();
}

void ScanSupervisor::drawArm() {
  SceneOverlay overlay;
  if (liveJoints_) {
    overlay = armLinks(*liveJoints_);
  }
  if (preview_) {
    const double duration = preview_->duration();
    double t = static_cast<double>(previewClock_.elapsed()) / 1000.0;
    if (previewWaitsForOperator_ && duration > 0.0) {
      t = std::fmod(t, duration + 0.5);  // loops, with a short rest at the goal
    }
    constexpr core::Rgb8 kGhost{0, 200, 230};
    const SceneOverlay ghost = armLinks(preview_->jointsAt(t), kGhost, false);  // lines only: the live arm shows
    overlay.thickLines.insert(overlay.thickLines.end(), ghost.thickLines.begin(), ghost.thickLines.end());
    const robot::SawyerModel model;
    const robot::CameraMount mount;
    for (std::size_t i = 1; i < preview_->path.size(); ++i) {
      overlay.lines.push_back({robot::cameraPose(model, preview_->path[i - 1], mount).translation().cast<float>(),
                               robot::cameraPose(model, preview_->path[i], mount).translation().cast<float>(), kGhost});
    }
    addFrustum(overlay, preview_->target, {255, 210, 0}, 0.16);
  }
  view_->setArmOverlay(overlay);
}

namespace {

/// Every persisted scan setting with its QSettings key: saving and restoring walk the same list.
template <typename Settings, typename Visit>
void forEachScanSetting(Settings& s, Visit&& visit) {
  visit(QStringLiteral("scan/preset"), s.preset);
  visit(QStringLiteral("scan/seed"), s.seed);
  visit(QStringLiteral("scan/views"), s.views);
  visit(QStringLiteral("scan/selection"), s.selection);
  visit(QStringLiteral("scan/planner"), s.planner);
  visit(QStringLiteral("scan/camera_profile"), s.cameraProfile);
  visit(QStringLiteral("scan/armd"), s.armd);
  visit(QStringLiteral("scan/sweeps"), s.sweeps);
  visit(QStringLiteral("scan/chains"), s.chains);
  visit(QStringLiteral("scan/alpha"), s.alpha);
  visit(QStringLiteral("scan/minParts"), s.minPartsPerObject);
  visit(QStringLiteral("scan/pipeline"), s.pipelineJson);
  visit(QStringLiteral("scan/previewMoves"), s.previewMoves);
  visit(QStringLiteral("scan/confirmMoves"), s.confirmMoves);
  visit(QStringLiteral("scan/realTimeArm"), s.realTimeArm);
  visit(QStringLiteral("scan/camera"), s.camera);
  visit(QStringLiteral("scan/rosColor"), s.rosColor);
  visit(QStringLiteral("scan/rosDepth"), s.rosDepth);
  visit(QStringLiteral("scan/rosInfo"), s.rosInfo);
  visit(QStringLiteral("scan/rosDepthUnits"), s.rosDepthUnits);
  visit(QStringLiteral("scan/mount_file"), s.mountFile);
}

/// The seed is stored as qulonglong (as it always was), the rules by name; the rest as QVariant holds them.
QVariant stored(std::uint64_t value) {
  return static_cast<qulonglong>(value);
}
QVariant stored(planning::ViewSelection value) {
  return QString::fromLatin1(planning::viewSelectionName(value));
}
QVariant stored(CameraChoice value) {
  return QString::fromLatin1(cameraChoiceName(value));
}
template <typename T>
QVariant stored(const T& value) {
  return QVariant::fromValue(value);
}
void load(const QVariant& value, std::uint64_t& out) {
  out = value.toULongLong();
}
/// An unknown name keeps the default.
void load(const QVariant& value, planning::ViewSelection& out) {
  out = planning::viewSelectionFromName(value.toString().toStdString()).value_or(out);
}
void load(const QVariant& value, CameraChoice& out) {
  out = cameraChoiceFromName(value.toString()).value_or(out);
}
template <typename T>
void load(const QVariant& value, T& out) {
  out = value.value<T>();
}

}  // namespace

QString ScanSupervisor::useColorModel(const QString& path) {
  const QString current = panel_->settings().pipelineJson;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse((current.isEmpty() ? defaultPipelineSettingsJson() : current).toStdString());
  } catch (const nlohmann::json::exception& e) {
    return tr("the pipeline settings are not JSON: %1").arg(QString::fromStdString(e.what()));
  }
  document["color_filter"]["model"] = path.toStdString();
  const QString json = QString::fromStdString(document.dump(2));
  if (const QString problem = pipelineSettingsProblem(json); !problem.isEmpty()) {
    return problem;
  }
  panel_->setPipelineJson(json);
  emit logLine(tr("The colour filter now uses the model %1; the next scan uses it (Scan ▸ Pipeline settings to "
                  "change)")
                   .arg(path));
  return {};
}

void ScanSupervisor::saveSettings() const {
  const ScanSettings s = panel_->settings();
  QSettings settings;
  forEachScanSetting(s, [&](const QString& key, const auto& value) { settings.setValue(key, stored(value)); });
}

void ScanSupervisor::restoreSettings() {
  const QSettings settings;
  ScanSettings s;
  // A key that is absent keeps its default.
  forEachScanSetting(s, [&](const QString& key, auto& value) { load(settings.value(key, stored(value)), value); });
  if (const QString error = s.pipelineJson.isEmpty() ? QString() : pipelineSettingsProblem(s.pipelineJson);
      !error.isEmpty()) {
    emit logLine(tr("Saved pipeline settings ignored: %1").arg(error));
    s.pipelineJson.clear();
  }
  panel_->setSettings(s);  // out-of-range values are clamped by the spin boxes, unknown names ignored
}

void ScanSupervisor::onView(const ViewUpdate& v) {
  if (!v.color.isNull()) {
    camera_->setImages(v.color, v.depth, v.depthFar);
  }
  planners_->addMove(v);
  if (v.index >= 0) {
    QString line = v.index == 0 ? tr("View 1 captured at the start view")
                                : tr("View %1 captured (%2, %3 s planning, %4 s motion)")
                                      .arg(v.index + 1)
                                      .arg(QString::fromStdString(v.move.planner))
                                      .arg(v.move.planMs / 1000.0, 0, 'f', 3)
                                      .arg(v.move.trajectoryDuration, 0, 'f', 2);
    if (v.posteriorMs > 0.0) {
      line += v.posteriorContinued
                  ? tr("; posterior updated in %1 ms (its chains continued)").arg(v.posteriorMs, 0, 'f', 0)
                  : tr("; first posterior in %1 ms").arg(v.posteriorMs, 0, 'f', 0);
    }
    emit logLine(line);
  }
  if (!v.overlay.empty()) {
    view_->setOverlay(v.overlay);
  }
  if (v.map) {
    map_ = v.map;
    if (panel_->display() == ScanDisplay::Map || !outcome_.map) {
      if (shownOnce_) {
        view_->updateCloud(map_);
      } else {
        view_->setCloud(map_);
        shownOnce_ = true;
      }
    }
  }
  // The scene as it grows — map, arm, frustums, candidates and target — stays in frame unless the operator has moved
  // the camera since the scan started.
  if (!view_->cameraMovedByUser()) {
    view_->frameBounds(sceneBounds());
  }
}

core::Bounds ScanSupervisor::sceneBounds() const {
  core::Bounds box = map_ ? map_->bounds() : core::Bounds{};
  for (const SceneOverlay* overlay : {&view_->overlay(), &view_->armOverlay()}) {
    const core::Bounds drawn = overlay->bounds();
    if (!drawn.empty()) {
      box.extend(drawn.min);
      box.extend(drawn.max);
    }
  }
  return box;
}

void ScanSupervisor::onSweep(const SweepUpdate& s) {
  chainPlot_->addSweep(s);
  if (s.sampleCloud) {
    sample_ = s.sampleCloud;
    // Recolour the parts by the live sample, at most 4 times a second.
    if (panel_->display() == ScanDisplay::Sample && (!sampleShown_.isValid() || sampleShown_.elapsed() > 250)) {
      view_->updateCloud(sample_);
      sampleShown_.start();
    }
  }
}

void ScanSupervisor::onFinished(const ScanOutcome& outcome) {
  outcome_ = outcome;
  panel_->setRunning(false);
  apples_->setApples(outcome.apples);
  view_->setOverlay(outcome.overlay);
  view_->setContext(outcome.context);
  surfaceBar_->setRange(tr("apple surface std (mm)"), 0.0, outcome.surfaceStdMax * 1000.0, core::ScalarPalette::Magma);
  surfaceBar_->setVisible(!outcome.overlay.meshes.empty());
  panel_->setStatus(tr("%n apple(s) found in %1 s", nullptr, static_cast<int>(outcome.apples.size()))
                        .arg(outcome.seconds, 0, 'f', 1));
  for (const auto& w : outcome.warnings) {
    emit logLine(tr("Warning: %1").arg(w));
  }
  emit logLine(tr("Segmentation: %1 s, %2")
                   .arg(outcome.segmentationSeconds, 0, 'f', 2)
                   .arg(outcome.segmentationContinued ? tr("the chains continued the scan's posterior")
                                                      : tr("the chains started afresh")));
  emit logLine(tr("Scan finished: %n apple(s)", nullptr, static_cast<int>(outcome.apples.size())));
  show(panel_->display());
  emit scanFinished();
}

bool ScanSupervisor::showRun(const RunOutcome& run, const QString& name) {
  if (session_->isRunning()) {
    return false;
  }
  endPreview();
  outcome_ = run.outcome;
  map_ = run.outcome.map;
  apples_->setApples(outcome_.apples);
  view_->setOverlay(outcome_.overlay);
  view_->setContext(outcome_.context);
  surfaceBar_->setVisible(false);
  chainPlot_->clear();
  chainPlot_->setBurnIn(run.burnIn);
  for (std::size_t chain = 0; chain < run.logJointTrace.size(); ++chain) {
    const auto& logJoint = run.logJointTrace[chain];
    for (std::size_t sweep = 0; sweep < logJoint.size(); ++sweep) {
      const int components = chain < run.componentTrace.size() && sweep < run.componentTrace[chain].size()
                                 ? run.componentTrace[chain][sweep]
                                 : 0;
      chainPlot_->addSweep({static_cast<int>(chain), static_cast<int>(sweep), logJoint[sweep], components, nullptr});
    }
  }
  panel_->setStatus(tr("%1: %n apple(s)", nullptr, static_cast<int>(outcome_.apples.size())).arg(name));
  emit logLine(tr("Showing the run %1: %n apple(s)", nullptr, static_cast<int>(outcome_.apples.size())).arg(name));
  show(panel_->display());
  return true;
}

void ScanSupervisor::show(ScanDisplay display) {
  colorBar_->setVisible(display == ScanDisplay::Entropy && outcome_.entropy);
  std::shared_ptr<const core::PointCloud> cloud;
  switch (display) {
    case ScanDisplay::Map:
      cloud = outcome_.map ? outcome_.map : map_;
      break;
    case ScanDisplay::Sample:
      cloud = sample_;
      break;
    case ScanDisplay::Objects:
      cloud = outcome_.objects;
      break;
    case ScanDisplay::Entropy:
      cloud = outcome_.entropy;
      colorBar_->setRange(tr("association entropy (bits)"), 0.0, outcome_.entropyMax);
      break;
  }
  if (display != ScanDisplay::Map) {
    view_->setColorMode(ColorMode::Rgb);  // a sample's, the objects' and the entropy's colours are the points' own
  }
  // The bar in the view: the entropy's while it is shown, else the apple surfaces' spread while they are drawn.
  if (display == ScanDisplay::Entropy && outcome_.entropy) {
    view_->setScalarBar(ScalarBarSpec{tr("entropy (bits)"), 0.0, outcome_.entropyMax, core::ScalarPalette::Viridis});
  } else if (!outcome_.overlay.meshes.empty() && outcome_.surfaceStdMax > 0.0) {
    view_->setScalarBar(
        ScalarBarSpec{tr("surface std (mm)"), 0.0, outcome_.surfaceStdMax * 1000.0, core::ScalarPalette::Magma});
  } else {
    view_->setScalarBar(std::nullopt);
  }
  if (cloud) {
    view_->updateCloud(cloud);
  }
}

}  // namespace pomeseg::widgets
