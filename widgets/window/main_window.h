/// @brief MainWindow: pomeseg's main window (3D view, docks, menus, file loading, screenshots).
#pragma once

#include "widgets/scan/scan_outcome.h"
#include "widgets/view/color_mode.h"
#include "widgets/window/scene_jobs.h"

#include <QFutureWatcher>
#include <QMainWindow>
#include <QPointer>
#include <QString>

#include <functional>
#include <memory>
#include <optional>
#include <stop_token>

class QAction;
class QActionGroup;
class QDockWidget;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QTreeWidget;

namespace pomeseg::widgets {

class BatchPanel;
class ColorBar;
class ViewReviewPanel;
class PointCloudView;
class ScanSupervisor;
class AnnotationSupervisor;
struct PickedPoint;

/// The docks arranged for one task (View menu; main_window_layouts.cpp): scanning, reviewing apples, labelling.
enum class TaskLayout { Scan, Review, Label };

/// The application window. Files load, and scans are simulated, on a worker thread (QtConcurrent);
/// results reach the GUI thread as shared_ptr<const PointCloud>; the window never blocks. One job
/// runs at a time; closing the window stops it.
///
/// In batch mode (`setBatchMode(true)`, used by `--screenshot`) errors go to stderr and end the
/// application with a non-zero status instead of opening a dialog.
///
/// Threading: GUI thread only.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  [[nodiscard]] PointCloudView* view() const { return view_; }
  /// The scan docks (control, camera, sampler, apples, planners) and their session.
  [[nodiscard]] ScanSupervisor* scan() const { return scan_; }
  [[nodiscard]] AnnotationSupervisor* annotation() const { return annotation_; }
  [[nodiscard]] ViewReviewPanel* review() const { return review_; }
  [[nodiscard]] ColorBar* heightColorBar() const { return heightBar_; }

  /// Starts loading `path` in the background; loadFinished() or loadFailed() follows.
  void openFile(const QString& path);
  /// Simulates a scan of a scene preset in the background and shows the merged views.
  void openDemo(const DemoOptions& options = {});
  /// Asks the running job to stop (a simulation stops within a view).
  void stopJob();
  [[nodiscard]] bool isLoading() const;
  /// The file path or simulation description of what is shown.
  [[nodiscard]] QString currentFile() const { return currentFile_; }
  /// Where scene presets are found (defaults to the installed or source-tree datasets folder).
  void setDatasetsDirectory(const QString& path) { datasets_ = path; }

  void setBatchMode(bool batch) { batch_ = batch; }
  /// Shows the task's docks where and as big as the task needs them and hides the others (Ctrl+Alt+1 / 2 / 3).
  void applyLayout(TaskLayout layout);
  /// The docks as at the first start (Ctrl+Alt+0).
  void resetLayout();
  [[nodiscard]] std::optional<TaskLayout> currentLayout() const { return currentLayout_; }
  /// Renders the view and writes it as PNG/JPEG (format from the suffix). Returns an error
  /// message, or an empty string on success.
  QString saveScreenshot(const QString& path);

  void setColorMode(ColorMode mode);
  void setPointSize(double size);

  /// Writes the current layout and view settings to QSettings (also done on close).
  void saveSettings() const;

  /// Appends one line to the log panel (and to stderr in batch mode).
  void log(const QString& line);

  /// File > Export Training Data without its dialogs: the shown run map's labels (RUN/map.pcd; the annotation side's
  /// when they cover its points, else the point estimate) propagated to every view of the run's session and written
  /// as `format` (coco, voc, yolo, masks) under `folder`, on a worker thread. trainingDataExported() or
  /// trainingDataFailed() follows; returns false (and says why) when nothing is started.
  bool exportTrainingData(const QString& format, const QString& folder);

  /// File > Open Batch without its dialog: the folder's items in the Batch dock (read on a worker).
  void openBatch(const QString& folder);
  /// Shows a run folder (a batch item's run) as a scan's outcome: its map, entropy, apples, chain traces; runShown()
  /// or runFailed() follows.
  void openBatchRun(const QString& runFolder, const QString& itemId);
  [[nodiscard]] BatchPanel* batchPanel() const { return batchPanel_; }

 signals:
  void loadFinished(const QString& path);
  void loadFailed(const QString& path, const QString& message);
  void trainingDataExported(const QString& summary);
  void trainingDataFailed(const QString& message);
  void runShown(const QString& itemId);
  void runFailed(const QString& message);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  /// Before something replaces the annotated cloud: asks about unsaved labels (save, continue with them kept for
  /// recovery, cancel) and ends annotating. False: the user cancelled.
  bool mayReplaceAnnotatedCloud(const QString& action);
  void createLayoutActions();
  /// The status bar's count and the Cloud panel follow the shown cloud, whoever set it (a scan, a run, a recovery).
  void describeShownCloud();
  void createActions();
  void createMenus();
  void createDocks();
  void restoreSettings();
  void startJob(const QString& what, std::function<LoadedScene(const std::stop_token&, core::ProgressSink&)> job);
  void onLoaded();
  void showCloudInfo(const LoadedScene& scene);
  void showPicked(const PickedPoint& picked);
  void addRecentFile(const QString& path);
  void rebuildRecentMenu();
  void chooseFileToOpen();
  void chooseScreenshotFile();
  void chooseTrainingDataExport();
  void createBatchDock();
  void chooseBatchToOpen();
  /// A shown run map (RUN/map.pcd): its views go to the 2D review.
  void showRunViews();
  void showShortcuts();
  void showAbout();
  void reportError(const QString& title, const QString& message);

  PointCloudView* view_ = nullptr;
  ScanSupervisor* scan_ = nullptr;
  AnnotationSupervisor* annotation_ = nullptr;
  QMenu* editMenu_ = nullptr;
  const core::PointCloud* describedCloud_ = nullptr;  ///< the cloud the Cloud panel describes (compared, not owned)
  QByteArray defaultState_;                           ///< the docks before any saved state was restored (Reset Layout)
  std::optional<TaskLayout> currentLayout_;
  QDockWidget* infoDock_ = nullptr;
  QDockWidget* logDock_ = nullptr;
  QDockWidget* reviewDock_ = nullptr;
  ViewReviewPanel* review_ = nullptr;
  QDockWidget* batchDock_ = nullptr;
  BatchPanel* batchPanel_ = nullptr;
  QTreeWidget* info_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QLabel* statusPoints_ = nullptr;
  QLabel* statusFrame_ = nullptr;
  QLabel* statusPick_ = nullptr;
  QProgressBar* progress_ = nullptr;
  ColorBar* heightBar_ = nullptr;  ///< in the status bar while points are coloured by height

  QAction* openAction_ = nullptr;
  QAction* stopAction_ = nullptr;
  QMenu* demoMenu_ = nullptr;
  QAction* screenshotAction_ = nullptr;
  QAction* quitAction_ = nullptr;
  QAction* resetCameraAction_ = nullptr;
  QAction* biggerPointsAction_ = nullptr;
  QAction* smallerPointsAction_ = nullptr;
  QAction* axesAction_ = nullptr;
  QActionGroup* colorGroup_ = nullptr;
  QActionGroup* upGroup_ = nullptr;
  QAction* colorActions_[3] = {};
  QAction* upActions_[2] = {};
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;

  class ProgressRelay;
  std::unique_ptr<ProgressRelay> relay_;
  std::stop_source jobStop_;
  QFutureWatcher<LoadedScene> loader_;
  QFutureWatcher<std::pair<bool, QString>> trainingExport_;                  ///< (succeeded, summary or error)
  QFutureWatcher<std::pair<std::optional<RunOutcome>, QString>> runReader_;  ///< (the run, or why not; item id)
  QString runShown_;
  QString datasets_;
  QString loadingFile_;
  QString currentFile_;
  bool batch_ = false;
};

}  // namespace pomeseg::widgets
