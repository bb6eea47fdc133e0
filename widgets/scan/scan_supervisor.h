/// @brief ScanSupervisor: wires a ScanSession to the scan docks (control, planners, apples, camera, sampler) and the 3D
/// view.
#pragma once

#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_session.h"

#include <QElapsedTimer>
#include <QObject>

#include <functional>
#include <memory>
#include <optional>

class QDockWidget;
class QMainWindow;
class QMenu;
class QTimer;

namespace pomeseg::widgets {

struct RunOutcome;

class PointCloudView;

/// Owns the session and the panels' docks (added to `window`). The view shows the map as it
/// grows, the current Gibbs sample while the sampler runs, then what the Show box selects.
///
/// Threading: GUI thread only; the session's worker never touches a widget.
class ScanSupervisor : public QObject {
  Q_OBJECT

 public:
  ScanSupervisor(QMainWindow* window, PointCloudView* view, const std::filesystem::path& datasets, QMenu* viewMenu);

  [[nodiscard]] ScanSession* session() const { return session_; }
  [[nodiscard]] ScanPanel* panel() const { return panel_; }
  [[nodiscard]] PlannerTable* planners() const { return planners_; }
  [[nodiscard]] ApplesTable* apples() const { return apples_; }
  [[nodiscard]] CameraPanel* camera() const { return camera_; }
  [[nodiscard]] ChainPlot* chainPlot() const { return chainPlot_; }
  [[nodiscard]] ColorBar* colorBar() const { return colorBar_; }
  [[nodiscard]] ColorBar* surfaceColorBar() const { return surfaceBar_; }
  [[nodiscard]] const ScanOutcome& outcome() const { return outcome_; }
  [[nodiscard]] QList<QDockWidget*> docks() const { return docks_; }

  /// As the Start button: false when a scan is already running.
  bool start(const ScanSettings& settings);
  /// As the Next view button: one more view, then pause (starts a scan in this mode when idle).
  void nextView(const ScanSettings& settings);
  /// The move being previewed (nullopt when none).
  [[nodiscard]] const std::optional<MovePreviewUpdate>& preview() const { return preview_; }
  void stop();
  void show(ScanDisplay display);
  /// Shows a finished run (File > Open Batch): its map in the display chosen, its apples, its chains' traces, as a
  /// scan's outcome would be; `name` goes to the status line. False (nothing changes) while a scan runs.
  bool showRun(const RunOutcome& run, const QString& name);
  /// The Scan panel's settings in QSettings ("scan/…"), written on close and read at start.
  /// The colour filter of the next scans uses the learned model `path` (the pipeline settings' color_filter.model);
  /// the problem, "" when set.
  [[nodiscard]] QString useColorModel(const QString& path);
  void saveSettings() const;
  void restoreSettings();

  /// Asked before a scan starts (the window asks about unsaved labels the scan's map would replace); false: the scan
  /// does not start.
  void setStartGuard(std::function<bool()> guard) { startGuard_ = std::move(guard); }

  /// The box round the map, the arm and the overlay (frustums, trajectory, candidates, target): what the view keeps in
  /// frame during a scan.
  [[nodiscard]] core::Bounds sceneBounds() const;

 signals:
  void logLine(const QString& line);
  void scanFinished();
  void scanFailed(const QString& message);

 private:
  std::function<bool()> startGuard_;
  QDockWidget* addDock(const QString& title, const QString& name, QWidget* widget, Qt::DockWidgetArea area);
  void onView(const ViewUpdate& view);
  void onSweep(const SweepUpdate& sweep);
  void onFinished(const ScanOutcome& outcome);
  void onPreview(const MovePreviewUpdate& preview);
  void decidePreview(bool execute);
  void endPreview();
  /// The live arm, and a preview's ghost arm, path and target, in the view's arm overlay.
  void drawArm();

  QMainWindow* window_;
  PointCloudView* view_;
  QMenu* viewMenu_;
  ScanSession* session_;
  ScanPanel* panel_;
  PlannerTable* planners_;
  ApplesTable* apples_;
  CameraPanel* camera_;
  ChainPlot* chainPlot_;
  ColorBar* colorBar_;
  ColorBar* surfaceBar_;
  QList<QDockWidget*> docks_;
  std::shared_ptr<const core::PointCloud> map_;
  std::shared_ptr<const core::PointCloud> sample_;
  ScanOutcome outcome_;
  bool shownOnce_ = false;
  QElapsedTimer sampleShown_;
  std::optional<robot::JointVector> liveJoints_;
  std::optional<MovePreviewUpdate> preview_;
  bool previewWaitsForOperator_ = false;
  QElapsedTimer previewClock_;
  QTimer* previewTimer_;
};

}  // namespace pomeseg::widgets
