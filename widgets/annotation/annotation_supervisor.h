/// @brief AnnotationSupervisor: wires an AnnotationSession to the 3D view, the Annotate dock, the Label and Edit
/// menus and crash recovery.
#pragma once

#include "engine/annotation/screen_selection.h"
#include "engine/core/point_labels.h"
#include "widgets/annotation/annotation_panel.h"
#include "widgets/annotation/annotation_recovery.h"
#include "widgets/annotation/annotation_session.h"
#include "widgets/annotation/color_model_trainer.h"

#include <QObject>
#include <QString>

#include <filesystem>
#include <optional>

class QAction;
class QDockWidget;
class QMainWindow;
class QMenu;
class QTimer;

namespace pomeseg::widgets {

class PointCloudView;

/// Owns the session, the panel (in the Annotate dock, tabbed with the Cloud dock), the Label menu's actions and the
/// recovery. It turns the view's left button into the current tool — a brush stroke, a box or a lasso selects on
/// screen (only what is visible unless Shift; Ctrl erases), a click fills or picks — and shows what the session
/// changes: the display copy, recoloured points, the review's item framed from the current viewing direction.
/// Unsaved labels are autosaved every interval (60 s), when annotating ends and on quit; a save removes them.
///
/// Threading: GUI thread only. A stroke's selection and recolouring run in the event handler (measured ≈ 20–40 ms
/// on 1M points, see docs/gui.md).
class AnnotationSupervisor : public QObject {
  Q_OBJECT

 public:
  using Tool = AnnotationSession::Tool;
  using Visibility = AnnotationSession::Visibility;
  using ReviewKind = AnnotationSession::ReviewKind;

  AnnotationSupervisor(QMainWindow* window, PointCloudView* view, QMenu* editMenu, QMenu* viewMenu);
  ~AnnotationSupervisor() override;
  AnnotationSupervisor(const AnnotationSupervisor&) = delete;
  AnnotationSupervisor& operator=(const AnnotationSupervisor&) = delete;

  [[nodiscard]] AnnotationSession* session() const { return session_; }
  [[nodiscard]] AnnotationPanel* panel() const { return panel_; }
  [[nodiscard]] QDockWidget* dock() const { return dock_; }
  [[nodiscard]] bool active() const { return session_->active(); }

  /// Starts annotating the view's current cloud (see AnnotationSession::begin); the problem, "" when annotating.
  [[nodiscard]] QString begin(std::optional<core::PointLabels> labels = std::nullopt);
  /// Ends annotating (autosaving unsaved work first).
  void end();
  /// Selects, as the tools do, the points a click at `position` (device pixels) reaches with the current fill tool;
  /// applies the current class / instance (Ctrl: erase). Points changed (0 while a region fill of a big cloud runs on
  /// a worker: AnnotationSession::fillFinished).
  std::size_t fillAt(QPointF position, Qt::KeyboardModifiers modifiers = {});
  /// Eyedropper: the current class and instance become those of the point at `position`.
  bool pickAt(QPointF position);
  /// Time of the last stroke update (selection, edit, recolouring), ms.
  [[nodiscard]] double lastStrokeMs() const { return lastStrokeMs_; }

  /// As the session's, and a successful save removes the recovery files.
  [[nodiscard]] QString save(const std::filesystem::path& path);
  [[nodiscard]] QString saveProject(const std::filesystem::path& path);
  /// Opens a project and shows its cloud.
  [[nodiscard]] QString openProject(const std::filesystem::path& path);
  /// Imports labels for the view's cloud (annotating it first when needed).
  [[nodiscard]] QString importLabels(const std::filesystem::path& path);
  /// Imports suggestions (a labelled cloud of the same points) for the view's cloud, to review and accept.
  [[nodiscard]] QString importSuggestions(const std::filesystem::path& path);

  /// Crash recovery (the folder defaults to <app data>/recovery).
  void setAutosaveInterval(int milliseconds);
  void setRecoveryDirectory(std::filesystem::path directory) { recovery_.setDirectory(std::move(directory)); }
  [[nodiscard]] const std::filesystem::path& recoveryDirectory() const { return recovery_.directory(); }
  /// Writes the recovery files now if there is unsaved work; an error message or "".
  [[nodiscard]] QString autosaveNow();
  [[nodiscard]] QString recoveryDescription() const { return recovery_.description(); }
  /// Shows the recovered cloud with its labels and goes on annotating (unsaved); error or "".
  [[nodiscard]] QString recover();
  void discardRecovery() { recovery_.discard(); }

  /// Trains a colour model from the labels being edited (apple against every other labelled class) on a worker;
  /// writes it into `colorModelDirectory()` and emits colorModelTrained. The problem, "" when started.
  [[nodiscard]] QString trainColorModel();
  [[nodiscard]] ColorModelTrainer* colorModelTrainer() const { return trainer_; }
  void setColorModelDirectory(std::filesystem::path directory) { colorModels_ = std::move(directory); }
  /// Where trained models go (default <app data>/colour-models).
  [[nodiscard]] const std::filesystem::path& colorModelDirectory() const { return colorModels_; }

 signals:
  void logLine(const QString& line);
  void labelsChanged();
  /// A colour model was trained from the labels and written to `model`.
  void colorModelTrained(const QString& model);

 private:
  [[nodiscard]] AnnotationActions createActions(QMenu* labelMenu);
  void onStroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers);
  /// The shown point nearest the cursor (device pixels) within a few pixels; a status line when none.
  std::optional<std::uint32_t> pointUnderCursor(QPointF position, bool visibleOnly);
  void frame(const Eigen::Vector3f& centroid, float extent);
  void editClasses();
  void updateUndoActions();

  QMainWindow* window_;
  PointCloudView* view_;
  AnnotationSession* session_;
  AnnotationPanel* panel_ = nullptr;
  bool busyCursor_ = false;  ///< the busy cursor shows while a background region fill runs
  QDockWidget* dock_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  AnnotationRecovery recovery_;
  ColorModelTrainer* trainer_ = nullptr;
  std::filesystem::path colorModels_;
  QTimer* autosave_ = nullptr;
  // The stroke in progress.
  annotation::SelectionShape stroke_;
  annotation::DepthImage depth_;
  annotation::ScreenProjection projection_;
  std::vector<std::uint32_t> strokePoints_;  ///< selected so far in this stroke (brush)
  double lastStrokeMs_ = 0.0;
};

}  // namespace pomeseg::widgets
