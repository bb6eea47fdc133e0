#include "widgets/window/main_window.h"

#include "engine/annotation/label_export.h"
#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/data_paths.h"
#include "engine/sim/scene_spec.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/annotation/view_review_panel.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/view/view_defaults.h"
#include "widgets/window/cloud_figures.h"
#include "widgets/window/key_bindings.h"
#include "widgets/window/label_file_dialog.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QImageWriter>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTreeWidget>
#include <QtConcurrent/QtConcurrentRun>

#include <atomic>
#include <cstdio>

namespace pomeseg::widgets {
namespace {

constexpr int kMaxRecentFiles = 8;

/// The file-dialog filter of the point cloud files (io::cloudFileExtensions(), either case), then all files.
QString cloudFileFilter() {
  QStringList patterns;
  for (const std::string& extension : io::cloudFileExtensions()) {
    const QString e = QString::fromStdString(extension);
    patterns << QStringLiteral("*%1").arg(e) << QStringLiteral("*%1").arg(e.toUpper());
  }
  return MainWindow::tr("Point clouds (%1);;All files (*)").arg(patterns.join(QLatin1Char(' ')));
}

}  // namespace

/// Forwards engine progress (any thread) to the status bar (GUI thread), at most ~30 updates/s.
class MainWindow::ProgressRelay final : public core::ProgressSink {
 public:
  explicit ProgressRelay(MainWindow* window) : window_(window) {}
  void report(std::string_view /*stage*/, double fraction, std::string_view message) override {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (now - last_.load() < 33 && fraction < 1.0) {
      return;
    }
    last_ = now;
    const int percent = static_cast<int>(fraction * 100.0);
    const QString text = QString::fromUtf8(message.data(), static_cast<qsizetype>(message.size()));
    QMetaObject::invokeMethod(
        window_,
        [w = window_, percent, text] {
          if (w->isLoading()) {
            w->progress_->setValue(percent);
            w->progress_->setFormat(text.isEmpty() ? QStringLiteral("%p%") : text + QStringLiteral("  %p%"));
          }
        },
        Qt::QueuedConnection);
  }

 private:
  MainWindow* window_;
  std::atomic<qint64> last_{0};
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), relay_(std::make_unique<ProgressRelay>(this)) {
  registerResources();
  setObjectName(QStringLiteral("MainWindow"));
  setWindowTitle(QStringLiteral("pomeseg"));
  setWindowIcon(QIcon(QStringLiteral(":/pomeseg/icons/pomeseg.svg")));
  view_ = new PointCloudView(this);
  view_->setObjectName(QStringLiteral("PointCloudView"));
  setCentralWidget(view_);

  statusPoints_ = new QLabel(tr("No cloud"), this);
  statusPoints_->setObjectName(QStringLiteral("StatusPoints"));
  statusFrame_ = new QLabel(this);
  statusPick_ = new QLabel(this);
  statusBar()->addWidget(statusPoints_);
  statusBar()->addWidget(statusPick_, 1);
  statusBar()->addPermanentWidget(statusFrame_);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  progress_->setMaximumWidth(320);
  progress_->setTextVisible(true);
  progress_->hide();
  statusBar()->addPermanentWidget(progress_);
  heightBar_ = new ColorBar(this);
  heightBar_->setObjectName(QStringLiteral("HeightColorBar"));
  heightBar_->setMinimumWidth(260);
  heightBar_->hide();
  statusBar()->addPermanentWidget(heightBar_);
  datasets_ = QString::fromStdString(io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR).string());

  createActions();
  createMenus();
  createDocks();
  createLayoutActions();
  defaultState_ = saveState();
  restoreSettings();

  connect(view_, &PointCloudView::pointPicked, this, &MainWindow::showPicked);
  connect(view_, &PointCloudView::pickMissed, this, [this] { statusPick_->setText(tr("Nothing under the cursor")); });
  connect(view_, &PointCloudView::frameRendered, this, [this](double ms, bool low) {
    const auto range = view_->heightRange();
    if (range) {
      heightBar_->setRange(tr("height (m)"), range->first, range->second);
    }
    heightBar_->setVisible(range.has_value());
    describeShownCloud();
    statusFrame_->setText(low ? tr("Frame %1 ms (moving: reduced detail)").arg(ms, 0, 'f', 0)
                              : tr("Frame %1 ms").arg(ms, 0, 'f', 0));
  });
  connect(&loader_, &QFutureWatcher<LoadedScene>::finished, this, &MainWindow::onLoaded);
  connect(&trainingExport_, &QFutureWatcher<std::pair<bool, QString>>::finished, this, [this] {
    const auto [ok, text] = trainingExport_.result();
    log(ok ? tr("Training data: %1").arg(text) : tr("Training data not exported: %1").arg(text));
    if (ok) {
      emit trainingDataExported(text);
    } else {
      emit trainingDataFailed(text);
    }
  });
}

MainWindow::~MainWindow() {
  scan_->stop();
  jobStop_.request_stop();
  loader_.waitForFinished();
  runReader_.waitForFinished();
}

void MainWindow::createActions() {
  openAction_ = new QAction(QIcon::fromTheme(QStringLiteral("document-open")), tr("&Open…"), this);
  openAction_->setShortcut(QKeySequence::Open);
  openAction_->setStatusTip(tr("Open a PCD or PLY point cloud"));
  connect(openAction_, &QAction::triggered, this, &MainWindow::chooseFileToOpen);

  stopAction_ = new QAction(tr("S&top Loading"), this);
  stopAction_->setShortcut(QKeySequence(Qt::Key_Escape));
  connect(stopAction_, &QAction::triggered, this, &MainWindow::stopJob);

  screenshotAction_ = new QAction(tr("Save &Screenshot…"), this);
  screenshotAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  connect(screenshotAction_, &QAction::triggered, this, &MainWindow::chooseScreenshotFile);

  quitAction_ = new QAction(tr("&Quit"), this);
  quitAction_->setShortcut(QKeySequence::Quit);
  connect(quitAction_, &QAction::triggered, this, &QWidget::close);

  resetCameraAction_ = new QAction(tr("&Reset Camera"), this);
  resetCameraAction_->setShortcut(QKeySequence(Qt::Key_R));
  connect(resetCameraAction_, &QAction::triggered, view_, &PointCloudView::resetCamera);

  biggerPointsAction_ = new QAction(tr("&Bigger Points"), this);
  biggerPointsAction_->setShortcuts({QKeySequence(Qt::Key_Plus), QKeySequence(Qt::Key_Equal)});
  connect(biggerPointsAction_, &QAction::triggered, this, [this] {
    setPointSize(view_->pointSize() + 1.0);
    statusBar()->showMessage(tr("Point size %1 px").arg(view_->pointSize()), 1500);
  });
  smallerPointsAction_ = new QAction(tr("&Smaller Points"), this);
  smallerPointsAction_->setShortcut(QKeySequence(Qt::Key_Minus));
  connect(smallerPointsAction_, &QAction::triggered, this, [this] {
    setPointSize(view_->pointSize() - 1.0);
    statusBar()->showMessage(tr("Point size %1 px").arg(view_->pointSize()), 1500);
  });

  axesAction_ = new QAction(tr("Orientation &Axes"), this);
  axesAction_->setCheckable(true);
  axesAction_->setChecked(true);
  axesAction_->setShortcut(QKeySequence(Qt::Key_A));
  connect(axesAction_, &QAction::toggled, view_, &PointCloudView::setOrientationAxesVisible);

  colorGroup_ = new QActionGroup(this);
  const std::pair<ColorMode, QString> colors[] = {{ColorMode::Rgb, tr("Colour by &RGB")},
                                                  {ColorMode::Height, tr("Colour by &Height")},
                                                  {ColorMode::Uniform, tr("&Uniform Colour")}};
  for (int i = 0; i < 3; ++i) {
    auto* action = new QAction(colors[i].second, colorGroup_);
    action->setCheckable(true);
    action->setShortcut(QKeySequence(Qt::Key_1 + i));
    action->setData(colorModeName(colors[i].first));
    const ColorMode mode = colors[i].first;
    connect(action, &QAction::triggered, this, [this, mode] { setColorMode(mode); });
    colorActions_[i] = action;
  }
  colorActions_[0]->setChecked(true);
  // Whoever changes the view's colour mode (a key, the menu, the Scan dock), the menu's check follows.
  connect(view_, &PointCloudView::colorModeChanged, this, [this](ColorMode mode) {
    for (QAction* a : colorActions_) {
      a->setChecked(a->data().toString() == colorModeName(mode));
    }
  });

  upGroup_ = new QActionGroup(this);
  upActions_[0] = new QAction(tr("Up Is +Z (Robot Base Frame)"), upGroup_);
  upActions_[1] = new QAction(tr("Up Is −Y (Camera Optical Frame)"), upGroup_);
  for (int i = 0; i < 2; ++i) {
    upActions_[i]->setCheckable(true);
    const UpAxis up = i == 0 ? UpAxis::PlusZ : UpAxis::MinusY;
    connect(upActions_[i], &QAction::triggered, this, [this, up] { view_->setUpAxis(up); });
  }
  upActions_[0]->setChecked(true);
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openAction_);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  demoMenu_ = file->addMenu(tr("Simulated &Orchard"));
  for (const std::string& name : sim::presetNames()) {
    const QString preset = QString::fromStdString(name);
    demoMenu_->addAction(preset, this, [this, preset] {
      DemoOptions options;
      options.preset = preset;
      openDemo(options);
    });
  }
  file->addAction(stopAction_);
  file->addSeparator();
  QAction* saveLabels = file->addAction(tr("Save &Labels…"), this, [this] {
    const QString path = askLabelSavePath(this, currentFile_);
    if (!path.isEmpty()) {
      if (const QString error = annotation_->save(path.toStdString()); !error.isEmpty()) {
        reportError(tr("Labels not saved"), error);
      }
    }
  });
  saveLabels->setShortcut(QKeySequence::Save);
  file->addAction(tr("&Import Labels…"), this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Import labels for the shown cloud"), QString(), labelFileFilter(true));
    if (!path.isEmpty()) {
      if (const QString error = annotation_->importLabels(path.toStdString()); !error.isEmpty()) {
        reportError(tr("Labels not imported"), error);
      }
    }
  });
  file->addAction(tr("Import Su&ggestions…"), this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Import suggestions for the shown cloud (e.g. transfer-labels output)"),
                                     QString(), tr("Labelled clouds (*.pcd *.ply)"));
    if (!path.isEmpty()) {
      if (const QString error = annotation_->importSuggestions(path.toStdString()); !error.isEmpty()) {
        reportError(tr("Suggestions not imported"), error);
      }
    }
  });
  file->addAction(tr("Open Label &Project…"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open an annotation project"), QString(),
                                                      tr("pomeseg projects (*.pomeseg)"));
    if (!path.isEmpty()) {
      if (const QString error = annotation_->openProject(path.toStdString()); !error.isEmpty()) {
        reportError(tr("Project not opened"), error);
      } else {
        setWindowTitle(tr("%1 — pomeseg").arg(QFileInfo(path).fileName()));
      }
    }
  });
  file->addAction(tr("Save Label P&roject…"), this, [this] {
    QString path = QFileDialog::getSaveFileName(this, tr("Save the annotation project"), QString(),
                                                tr("pomeseg projects (*.pomeseg)"));
    if (path.isEmpty()) {
      return;
    }
    if (!path.endsWith(QStringLiteral(".pomeseg"))) {
      path += QStringLiteral(".pomeseg");
    }
    if (const QString error = annotation_->saveProject(path.toStdString()); !error.isEmpty()) {
      reportError(tr("Project not saved"), error);
    }
  });
  file->addAction(tr("Open &Batch…"), this, &MainWindow::chooseBatchToOpen)
      ->setToolTip(tr("A batch folder (pomeseg-cli batch run / slurm): its items, their status and figures"));
  file->addAction(tr("Export &Training Data…"), this, &MainWindow::chooseTrainingDataExport)
      ->setToolTip(tr("The shown run's labels propagated to every view of its session: COCO, VOC, YOLO or mask PNGs "
                      "with visible and amodal masks"));
  file->addSeparator();
  file->addAction(screenshotAction_);
  file->addSeparator();
  file->addAction(quitAction_);

  editMenu_ = menuBar()->addMenu(tr("&Edit"));
  viewMenu_ = menuBar()->addMenu(tr("&View"));
  viewMenu_->addAction(resetCameraAction_);
  viewMenu_->addSeparator();
  for (QAction* a : colorActions_) {
    viewMenu_->addAction(a);
  }
  viewMenu_->addSeparator();
  viewMenu_->addAction(biggerPointsAction_);
  viewMenu_->addAction(smallerPointsAction_);
  viewMenu_->addSeparator();
  for (QAction* a : upActions_) {
    viewMenu_->addAction(a);
  }
  viewMenu_->addAction(axesAction_);
  // Overlay switches, each on at start: a checkable View action with its key, wired to the view.
  const auto addSwitch = [&](const QString& text, const char* name, Qt::Key key, const QString& tip,
                             void (PointCloudView::*slot)(bool)) {
    QAction* action = viewMenu_->addAction(text);
    action->setObjectName(QString::fromLatin1(name));
    action->setCheckable(true);
    action->setChecked(true);
    action->setShortcut(QKeySequence(key));
    action->setToolTip(tip);
    connect(action, &QAction::toggled, view_, slot);
  };
  addSwitch(tr("Apple &Surfaces"), "AppleSurfacesAction", Qt::Key_S,
            tr("Draw the apples' reconstructed surfaces (translucent) or hide them to see the points"),
            &PointCloudView::setSurfacesVisible);
  addSwitch(tr("Apple &Ids"), "AppleIdsAction", Qt::Key_T,
            tr("Label each found apple with its id (as in the Apples dock) beside it in the view"),
            &PointCloudView::setLabelsVisible);
  addSwitch(tr("Filtered-out &Context"), "ContextAction", Qt::Key_C,
            tr("After a scan, draw the points the colour filter removed as dim grey context around the apples"),
            &PointCloudView::setContextVisible);
  viewMenu_->addSeparator();

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QAction* shortcuts = help->addAction(tr("&Keyboard and Mouse…"), this, &MainWindow::showShortcuts);
  shortcuts->setShortcut(QKeySequence::HelpContents);
  help->addAction(tr("&About pomeseg…"), this, &MainWindow::showAbout);
  help->addAction(tr("About &Qt…"), qApp, &QApplication::aboutQt);
}

void MainWindow::createDocks() {
  info_ = new QTreeWidget(this);
  info_->setObjectName(QStringLiteral("CloudInfo"));
  info_->setColumnCount(2);
  info_->setHeaderLabels({tr("Property"), tr("Value")});
  info_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  info_->setRootIsDecorated(false);
  infoDock_ = new QDockWidget(tr("Cloud"), this);
  infoDock_->setObjectName(QStringLiteral("CloudDock"));
  infoDock_->setWidget(info_);
  addDockWidget(Qt::RightDockWidgetArea, infoDock_);

  log_ = new QPlainTextEdit(this);
  log_->setObjectName(QStringLiteral("Log"));
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  logDock_ = new QDockWidget(tr("Log"), this);
  logDock_->setObjectName(QStringLiteral("LogDock"));
  logDock_->setWidget(log_);
  addDockWidget(Qt::BottomDockWidgetArea, logDock_);

  viewMenu_->addAction(infoDock_->toggleViewAction());
  viewMenu_->addAction(logDock_->toggleViewAction());

  scan_ = new ScanSupervisor(this, view_, datasets_.toStdString(), viewMenu_);
  connect(scan_, &ScanSupervisor::logLine, this, &MainWindow::log);
  annotation_ = new AnnotationSupervisor(this, view_, editMenu_, viewMenu_);
  connect(annotation_, &AnnotationSupervisor::logLine, this, &MainWindow::log);
  connect(annotation_, &AnnotationSupervisor::colorModelTrained, this, [this](const QString& model) {
    if (const QString problem = scan_->useColorModel(model); !problem.isEmpty()) {
      log(tr("The colour model could not be set for scans: %1").arg(problem));
    }
  });
  connect(scan_, &ScanSupervisor::scanFinished, this, [this] {
    // The segmentation's point estimate: suggestions for annotating the scanned map.
    if (const QString error = annotation_->session()->setSuggestions(scan_->outcome().preLabels,
                                                                     scan_->outcome().pointPart, tr("the scan"));
        !error.isEmpty()) {
      log(tr("No suggestions from the scan: %1").arg(error));
    }
  });
  // The 2D review of a run's views (a shown RUN/map.pcd); fixes go to the annotation's labels.
  scan_->setStartGuard([this] { return mayReplaceAnnotatedCloud(tr("Start the scan")); });
  review_ = new ViewReviewPanel(annotation_->session(),
                                [this] { return annotation_->session()->active() || annotation_->begin().isEmpty(); });
  connect(review_, &ViewReviewPanel::logLine, this, &MainWindow::log);
  reviewDock_ = new QDockWidget(tr("Views (2D review)"), this);
  reviewDock_->setObjectName(QStringLiteral("ViewReviewDock"));
  reviewDock_->setWidget(review_);
  addDockWidget(Qt::RightDockWidgetArea, reviewDock_);
  reviewDock_->hide();
  viewMenu_->addAction(reviewDock_->toggleViewAction());
  createBatchDock();
  // Esc (File > Stop) stops a load and a scan alike: it is always enabled.
  stopAction_->setText(tr("S&top (load, scan and arm)"));
  stopAction_->setEnabled(true);
}

void MainWindow::restoreSettings() {
  const ViewDefaults defaults = loadViewDefaults(QStringLiteral(":/pomeseg/config/default.json"));
  if (!defaults.problems.isEmpty()) {
    log(tr("Default configuration: %1").arg(defaults.problems));
  }
  view_->setBackground(defaults.backgroundTop, defaults.backgroundBottom);
  view_->setLevelOfDetailBudget(defaults.levelOfDetailPoints);
  QSettings settings;
  if (!restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray())) {
    resize(1280, 800);
  }
  if (!restoreState(settings.value(QStringLiteral("window/state")).toByteArray())) {
    resizeDocks({infoDock_}, {300}, Qt::Horizontal);  // first start: a slim log, a readable info panel
    resizeDocks({logDock_}, {140}, Qt::Vertical);
  }
  if (const auto mode = colorModeFromName(
          settings.value(QStringLiteral("view/colorMode"), colorModeName(defaults.colorMode)).toString())) {
    setColorMode(*mode);
  }
  setPointSize(settings.value(QStringLiteral("view/pointSize"), defaults.pointSize).toDouble());
  axesAction_->setChecked(settings.value(QStringLiteral("view/orientationAxes"), true).toBool());
  scan_->restoreSettings();
  rebuildRecentMenu();
}

void MainWindow::saveSettings() const {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("view/colorMode"), colorModeName(view_->colorMode()));
  settings.setValue(QStringLiteral("view/pointSize"), view_->pointSize());
  settings.setValue(QStringLiteral("view/orientationAxes"), axesAction_->isChecked());
  scan_->saveSettings();
}

bool MainWindow::mayReplaceAnnotatedCloud(const QString& action) {
  if (!annotation_->active()) {
    return true;
  }
  if (annotation_->session()->document().modified() && !batch_) {
    QMessageBox box(QMessageBox::Question, action,
                    tr("The labels of the shown cloud are not saved. %1 replaces the cloud in the view.").arg(action),
                    QMessageBox::NoButton, this);
    QPushButton* save = box.addButton(tr("Save Labels…"), QMessageBox::AcceptRole);
    QPushButton* anyway = box.addButton(tr("Continue (labels kept for recovery)"), QMessageBox::DestructiveRole);
    box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(save);
    box.setObjectName(QStringLiteral("UnsavedLabelsPrompt"));
    box.exec();
    if (box.clickedButton() == save) {
      const QString path = askLabelSavePath(this, currentFile_);
      if (path.isEmpty()) {
        return false;
      }
      if (const QString error = annotation_->save(path.toStdString()); !error.isEmpty()) {
        reportError(tr("Labels not saved"), error);
        return false;
      }
    } else if (box.clickedButton() != anyway) {
      return false;
    }
  }
  annotation_->end();  // autosaves unsaved work; the Annotate dock now says nothing is being annotated
  log(tr("Annotation ended: %1").arg(action.toLower()));
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  scan_->stop();
  if (const QString error = annotation_->autosaveNow(); !error.isEmpty()) {
    log(tr("Unsaved labels could not be kept: %1").arg(error));
  }
  jobStop_.request_stop();
  if (!batch_) {
    saveSettings();
  }
  QMainWindow::closeEvent(event);
}

void MainWindow::setColorMode(ColorMode mode) {
  view_->setColorMode(mode);  // the menu's check follows through PointCloudView::colorModeChanged
}

void MainWindow::setPointSize(double size) {
  view_->setPointSize(size);
}

void MainWindow::openFile(const QString& path) {
  startJob(tr("Loading %1").arg(QFileInfo(path).fileName()),
           [path](const std::stop_token&, core::ProgressSink&) { return loadCloudFile(path); });
}

void MainWindow::openDemo(const DemoOptions& options) {
  const std::filesystem::path datasets = datasets_.toStdString();
  startJob(tr("Simulating a scan of %1").arg(options.preset),
           [options, datasets](const std::stop_token& stop, core::ProgressSink& sink) {
             return simulateDemo(options, datasets, core::Progress(sink, "demo"), stop);
           });
}

void MainWindow::stopJob() {
  scan_->stop();
  if (isLoading()) {
    jobStop_.request_stop();
    log(tr("Stopping %1…").arg(loadingFile_));
  }
}

void MainWindow::startJob(const QString& what,
                          std::function<LoadedScene(const std::stop_token&, core::ProgressSink&)> job) {
  if (isLoading()) {
    reportError(tr("Busy"), tr("%1 is still running; stop it (Esc) or wait until it is shown.").arg(loadingFile_));
    return;
  }
  loadingFile_ = what;
  jobStop_ = std::stop_source();
  openAction_->setEnabled(false);
  demoMenu_->setEnabled(false);
  stopAction_->setEnabled(true);
  progress_->setValue(0);
  progress_->setFormat(what + QStringLiteral("…"));
  progress_->show();
  statusPoints_->setText(what + QStringLiteral("…"));
  log(what);
  loader_.setFuture(QtConcurrent::run(
      [job = std::move(job), stop = jobStop_.get_token(), sink = relay_.get()] { return job(stop, *sink); }));
}

bool MainWindow::isLoading() const {
  return loader_.isRunning();
}

void MainWindow::onLoaded() {
  openAction_->setEnabled(true);
  demoMenu_->setEnabled(true);
  progress_->hide();
  const LoadedScene scene = loader_.result();
  loadingFile_.clear();
  if (!scene.cloud) {
    statusPoints_->setText(currentFile_.isEmpty() ? tr("No cloud")
                                                  : tr("%1 points").arg(formatCount(view_->shownPoints())));
    reportError(tr("Cannot open"), scene.error);
    emit loadFailed(scene.source, scene.error);
    return;
  }
  currentFile_ = scene.source;
  annotation_->end();  // a new cloud: annotating it starts afresh (the old labels were autosaved)
  (void)annotation_->session()->setSuggestions({}, {}, {});
  upActions_[scene.up == UpAxis::PlusZ ? 0 : 1]->setChecked(true);
  view_->setCloud(scene.cloud, scene.up);
  if (QFileInfo::exists(scene.source)) {
    view_->facePrincipalPlane();  // a file: face its surface (a simulated scene keeps the view from the robot)
  }
  showCloudInfo(scene);
  for (const auto& w : scene.warnings) {
    log(tr("%1: %2").arg(scene.title, w));
  }
  statusPoints_->setText(tr("%1 points").arg(formatCount(view_->shownPoints())));
  setWindowTitle(tr("%1 — pomeseg").arg(scene.title));
  if (!batch_ && QFileInfo::exists(scene.source)) {
    addRecentFile(scene.source);  // scripted runs (--screenshot) leave the user's settings alone
  }
  log(tr("Showing %1: %2 points").arg(scene.source, formatCount(view_->shownPoints())));
  showRunViews();
  emit loadFinished(scene.source);
}

void MainWindow::showRunViews() {
  const std::filesystem::path shown = currentFile_.toStdString();
  const bool run = shown.filename() == "map.pcd" && std::filesystem::exists(shown.parent_path() / "report.json");
  if (!run) {
    (void)review_->setRun({});
    return;
  }
  if (const QString error = review_->setRun(shown.parent_path()); !error.isEmpty()) {
    log(tr("No 2D review of this run's views: %1").arg(error));
  } else {
    log(tr("Its %1 view(s) can be reviewed in 2D (View > Views (2D review))").arg(review_->viewCount()));
  }
}

void MainWindow::showCloudInfo(const LoadedScene& scene) {
  info_->clear();
  for (const auto& [key, value] : scene.info) {
    auto* item = new QTreeWidgetItem(info_, {key, value});
    item->setToolTip(1, value);
  }
  describedCloud_ = view_->cloud().get();
}

void MainWindow::describeShownCloud() {
  if (isLoading()) {
    return;  // the status bar says what is loading
  }
  const std::shared_ptr<const core::PointCloud> cloud = view_->cloud();
  statusPoints_->setText(cloud ? tr("%1 points").arg(formatCount(view_->shownPoints())) : tr("No cloud"));
  if (cloud.get() == describedCloud_) {
    return;
  }
  // A cloud the window did not load itself (a scan's map, its live sample or result, recovered labels' cloud): its
  // own figures replace those of the file shown before.
  describedCloud_ = cloud.get();
  info_->clear();
  if (!cloud) {
    return;
  }
  const auto add = [this](const QString& key, const QString& value) {
    auto* item = new QTreeWidgetItem(info_, {key, value});
    item->setToolTip(1, value);
  };
  add(tr("Shown"),
      scan_->session()->isRunning() ? tr("the scan's map, as it grows") : tr("not a file (a scan or run)"));
  add(tr("Points"), formatCount(cloud->size()));
  if (const core::Bounds b = cloud->bounds(); !b.empty()) {
    add(tr("Extent (m)"), formatVector(b.extent()));
    add(tr("Min (m)"), formatVector(b.min));
    add(tr("Max (m)"), formatVector(b.max));
  }
  QStringList fields;
  for (const auto& f : cloud->fields) {
    fields << QString::fromStdString(f.name);
  }
  add(tr("Colours"), cloud->hasColors() ? tr("yes") : tr("no"));
  if (!fields.isEmpty()) {
    add(tr("Fields"), fields.join(QStringLiteral(", ")));
  }
}

void MainWindow::showPicked(const PickedPoint& picked) {
  QString text = tr("Point %1 at (%2) m").arg(picked.index).arg(formatVector(picked.position));
  if (picked.color) {
    text += tr("  rgb %1 %2 %3").arg(picked.color->r).arg(picked.color->g).arg(picked.color->b);
  }
  statusPick_->setText(text);
  log(text);
}

void MainWindow::addRecentFile(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value(QStringLiteral("files/recent")).toStringList();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  recent.removeAll(absolute);
  recent.prepend(absolute);
  while (recent.size() > kMaxRecentFiles) {
    recent.removeLast();
  }
  settings.setValue(QStringLiteral("files/recent"), recent);
  settings.setValue(QStringLiteral("files/lastDirectory"), QFileInfo(absolute).absolutePath());
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings().value(QStringLiteral("files/recent")).toStringList();
  for (const QString& path : recent) {
    recentMenu_->addAction(QFileInfo(path).fileName(), this, [this, path] { openFile(path); })->setToolTip(path);
  }
  recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::chooseFileToOpen() {
  const QString dir = QSettings().value(QStringLiteral("files/lastDirectory")).toString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Open Point Cloud"), dir, cloudFileFilter());
  if (!path.isEmpty()) {
    openFile(path);
  }
}

QString MainWindow::saveScreenshot(const QString& path) {
  const QImage image = view_->renderImage();
  QImageWriter writer(path);
  if (!writer.write(image)) {
    return tr("%1: cannot write screenshot: %2").arg(path, writer.errorString());
  }
  log(tr("Saved screenshot %1 (%2 × %3 px)").arg(path).arg(image.width()).arg(image.height()));
  return {};
}

void MainWindow::chooseScreenshotFile() {
  const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"));
  const QString dir = QSettings().value(QStringLiteral("files/lastDirectory")).toString();
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save Screenshot"), dir + QStringLiteral("/pomeseg-%1.png").arg(stamp), tr("Images (*.png *.jpg)"));
  if (path.isEmpty()) {
    return;
  }
  if (const QString error = saveScreenshot(path); !error.isEmpty()) {
    reportError(tr("Cannot save screenshot"), error);
  } else {
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
  }
}

void MainWindow::showShortcuts() {
  QMessageBox box(QMessageBox::Information, tr("Keyboard and Mouse"), keyBindingsHtml(keyBindings(*this)),
                  QMessageBox::Close, this);
  box.setTextFormat(Qt::RichText);
  box.exec();
}

void MainWindow::showAbout() {
  QMessageBox::about(this, tr("About pomeseg"),
                     tr("<h3>pomeseg %1</h3>"
                        "<p>Multi-view probabilistic segmentation of pome fruit with a low-cost RGB-D camera.</p>"
                        "<p>Qt %2, VTK 9.1, PCL 1.13.</p>")
                         .arg(QApplication::applicationVersion(), QString::fromLatin1(qVersion())));
}

void MainWindow::reportError(const QString& title, const QString& message) {
  log(tr("Error: %1").arg(message));
  if (batch_) {
    std::fprintf(stderr, "pomeseg: %s\n", qPrintable(QString(message).replace(QLatin1Char('\n'), QLatin1Char(' '))));
    return;
  }
  QMessageBox::warning(this, title, message);
}

void MainWindow::log(const QString& line) {
  log_->appendPlainText(QStringLiteral("%1  %2").arg(QTime::currentTime().toString(QStringLiteral("HH:mm:ss")), line));
}

}  // namespace pomeseg::widgets
