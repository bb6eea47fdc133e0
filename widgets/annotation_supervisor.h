/// @brief AnnotationSupervisor: the Annotate dock — label the shown cloud with brush / box / lasso, classes and instances, undo / redo, save and export.
#pragma once

#include "engine/annotation/label_document.h"
#include "engine/annotation/screen_selection.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>
#include <optional>

class QAction;
class QCheckBox;
class QComboBox;
class QDockWidget;
class QLabel;
class QMainWindow;
class QMenu;
class QPushButton;
class QSpinBox;
class QTimer;

namespace pomeseg::widgets {

class PointCloudView;

/// Labels the cloud the view shows. Turning annotation on takes the view's cloud (its labels
/// start unlabelled, or from a run's point estimate / a labelled file), colours each labelled
/// point by its class (apples: by instance), and turns the view's left button into the tool:
/// a brush stroke, a box or a lasso; Shift adds to "only visible" the points behind, Ctrl
/// erases (sets "unlabelled"). Each stroke is one undoable edit.
///
/// Threading: GUI thread only. A stroke's selection and recolouring run in the event handler
/// (measured ≈ 20–40 ms on 1M points, see README).
class AnnotationSupervisor : public QObject {
  Q_OBJECT

 public:
  AnnotationSupervisor(QMainWindow* window, PointCloudView* view, QMenu* editMenu, QMenu* viewMenu);

  enum class Tool { Brush, Box, Lasso };

  /// Starts annotating the view's current cloud with `labels` (unlabelled when empty or of
  /// another size). False when the view shows nothing.
  bool begin(std::optional<core::PointLabels> labels = std::nullopt);
  void end();
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const annotation::LabelDocument& document() const { return document_; }
  [[nodiscard]] const core::ClassTable& classes() const { return table_; }
  void setClassTable(core::ClassTable table);
  void setCurrentClass(std::uint16_t id);
  void setCurrentInstance(std::uint16_t instance);
  [[nodiscard]] std::uint16_t currentClass() const;
  [[nodiscard]] std::uint16_t currentInstance() const;
  void setTool(Tool tool);
  void setBrushRadius(int pixels);
  void setVisibleOnly(bool on);
  /// Undo / redo as the Edit menu does.
  bool undo();
  bool redo();
  /// Writes the labels: .pcd / .ply (labelled cloud), .label (SemanticKITTI, with .bin beside),
  /// .json (apples.json of the labelled apples). Returns an error message, empty on success.
  [[nodiscard]] QString save(const std::filesystem::path& path);
  /// Opens labels for the shown cloud from a labelled .pcd/.ply of the same points, a .label,
  /// or a run folder's point estimate; returns an error message (nothing changes on error).
  [[nodiscard]] QString importLabels(const std::filesystem::path& path);
  /// Crash recovery: unsaved labels are written to the recovery folder every autosave interval
  /// (default 60 s), when annotating ends and on quit; a successful save() removes them. The
  /// folder defaults to <app data>/recovery.
  void setAutosaveInterval(int milliseconds);
  void setRecoveryDirectory(std::filesystem::path directory);
  [[nodiscard]] const std::filesystem::path& recoveryDirectory() const { return recoveryDirectory_; }
  /// Writes the recovery files now if there is unsaved work; returns an error message or "".
  QString autosaveNow();
  /// What the recovery folder holds ("" when nothing): one line for the operator.
  [[nodiscard]] QString recoveryDescription() const;
  /// Shows the recovered cloud with its labels and goes on annotating (unsaved); error or "".
  QString recover();
  void discardRecovery();
  /// Time of the last stroke update (selection, edit, recolouring), ms.
  [[nodiscard]] double lastStrokeMs() const { return lastStrokeMs_; }
  [[nodiscard]] QDockWidget* dock() const { return dock_; }

 signals:
  void logLine(const QString& line);
  void labelsChanged();

 private:
  void onStroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers);
  /// Applies the current class / instance (Ctrl: erase) to strokePoints_ as one edit.
  void applySelection(Qt::KeyboardModifiers modifiers, const QString& what);
  /// Undo (back) or redo one edit and recolour the points it touched.
  bool step(bool back);
  void recolor(const std::vector<std::uint32_t>& points);
  void recolorAll();
  void updateState();
  [[nodiscard]] core::Rgb8 colorOf(std::size_t point) const;

  QMainWindow* window_;
  PointCloudView* view_;
  QDockWidget* dock_ = nullptr;
  QCheckBox* enabled_ = nullptr;
  QComboBox* class_ = nullptr;
  QSpinBox* instance_ = nullptr;
  QPushButton* newInstance_ = nullptr;
  QComboBox* tool_ = nullptr;
  QSpinBox* radius_ = nullptr;
  QCheckBox* visibleOnly_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;

  core::ClassTable table_ = core::ClassTable::standard();
  annotation::LabelDocument document_;
  std::shared_ptr<const core::PointCloud> source_;  ///< the cloud as opened (its own colours)
  std::shared_ptr<core::PointCloud> shown_;         ///< the same points coloured by label (the view shows it)
  bool active_ = false;
  annotation::SelectionShape stroke_;
  annotation::DepthImage depth_;
  annotation::ScreenProjection projection_;
  std::vector<std::uint32_t> strokePoints_;  ///< selected so far in this stroke (brush)
  double lastStrokeMs_ = 0.0;
  std::filesystem::path recoveryDirectory_;
  QTimer* autosave_ = nullptr;
  std::size_t autosavedEdits_ = static_cast<std::size_t>(-1);  ///< document state last autosaved
};

}  // namespace pomeseg::widgets
