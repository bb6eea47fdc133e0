/// @brief AnnotationSupervisor: the Annotate dock — label the shown cloud (brush, box, lasso, fills), classes and instances, review by entropy, undo / redo, projects and exports.
#pragma once

#include "engine/annotation/label_document.h"
#include "engine/annotation/region_fill.h"
#include "engine/annotation/review.h"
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
/// start unlabelled, or from a labelled file / project), colours each labelled point by its
/// class (apples: by instance), and turns the view's left button into the tool: a brush stroke,
/// a box or a lasso, a click for supervoxel fill, connected-region fill or pick (eyedropper);
/// Shift adds to "only visible" the points behind, Ctrl erases (sets "unlabelled"). Each stroke,
/// fill, merge, split or accepted suggestion is one undoable edit.
///
/// Suggestions (the segmentation's point estimate with each part's association entropy, from a
/// finished scan or a run folder) are not labels until accepted: the review walks the suggested
/// objects or the parts from the highest entropy down, highlights and frames each; accepting
/// an object labels its points as a new instance.
///
/// Threading: GUI thread only. A stroke's selection and recolouring run in the event handler
/// (measured ≈ 20–40 ms on 1M points, see README); supervoxels of a cloud without a "part"
/// field are computed on the GUI thread at the first supervoxel fill (once per cloud).
class AnnotationSupervisor : public QObject {
  Q_OBJECT

 public:
  AnnotationSupervisor(QMainWindow* window, PointCloudView* view, QMenu* editMenu, QMenu* viewMenu);

  enum class Tool { Brush, Box, Lasso, SupervoxelFill, RegionFill, Pick };
  enum class Visibility { All, HideLabelled, OnlyCurrentClass };
  enum class ReviewKind { Objects, Parts };

  /// Starts annotating the view's current cloud with `labels` (unlabelled when empty or of
  /// another size); without labels, when the view still shows the cloud annotated last, goes on
  /// with its labels and undo history. False when the view shows nothing.
  bool begin(std::optional<core::PointLabels> labels = std::nullopt);
  void end();
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const annotation::LabelDocument& document() const { return document_; }
  [[nodiscard]] const core::ClassTable& classes() const { return table_; }
  /// Replaces the class list; refused (error message) when the table is unusable or the labels
  /// being edited use a class it lacks. "" on success.
  QString setClassTable(core::ClassTable table);
  void setCurrentClass(std::uint16_t id);
  void setCurrentInstance(std::uint16_t instance);
  [[nodiscard]] std::uint16_t currentClass() const;
  [[nodiscard]] std::uint16_t currentInstance() const;
  void setTool(Tool tool);
  void setBrushRadius(int pixels);
  void setVisibleOnly(bool on);
  void setVisibility(Visibility visibility);
  [[nodiscard]] Visibility visibility() const;

  /// Suggested labels for the shown cloud (same size), each point's part (may be empty).
  /// Error message or "".
  QString setSuggestions(core::PointLabels suggestions, std::vector<std::int32_t> pointPart, const QString& origin);
  [[nodiscard]] bool hasSuggestions() const { return suggestions_.has_value(); }
  void setReviewKind(ReviewKind kind);
  [[nodiscard]] const std::vector<annotation::ReviewItem>& reviewItems() const { return review_; }
  [[nodiscard]] int reviewIndex() const { return reviewIndex_; }
  /// Goes to the next / previous item (highlighted and framed in the view); false at the end.
  bool reviewNext();
  bool reviewPrevious();
  /// The current item: an object becomes a new instance of its suggested class; a part gets the
  /// current class and instance. Then goes to the next item. Points changed.
  std::size_t acceptReviewItem();
  /// Every suggested object not yet labelled becomes an instance (one edit). Points changed.
  std::size_t acceptAllObjects();
  /// Instance `from` joins `into` (one edit); split divides `instance` in two (2-means on the
  /// positions), the far half getting a new id. Points changed.
  std::size_t mergeInstance(std::uint16_t from, std::uint16_t into);
  std::size_t splitInstance(std::uint16_t instance);
  /// Selects, as the tools do, the points a click at `position` (device pixels) reaches with the
  /// current fill tool; applies the current class / instance (Ctrl: erase). Points changed.
  std::size_t fillAt(QPointF position, Qt::KeyboardModifiers modifiers = {});
  /// Eyedropper: the current class and instance become those of the point at `position`.
  bool pickAt(QPointF position);

  /// An annotation project (*.pomeseg: the cloud, labels, class table, suggestions). "" on success.
  [[nodiscard]] QString saveProject(const std::filesystem::path& path);
  [[nodiscard]] QString openProject(const std::filesystem::path& path);

  /// Undo / redo as the Edit menu does.
  bool undo();
  bool redo();
  /// Writes the labels: .pcd / .ply (labelled cloud), .label (SemanticKITTI, with .bin beside),
  /// .json (apples.json of the labelled apples). Returns an error message, empty on success.
  [[nodiscard]] QString save(const std::filesystem::path& path);
  /// Opens labels for the shown cloud from a labelled .pcd/.ply of the same points or a .label;
  /// a run folder's point estimate becomes suggestions (see setSuggestions). Returns an error
  /// message (nothing changes on error).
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
  void buildPanel(QWidget* panel);
  void onStroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers);
  /// Applies `change` to `points` as one edit named `description`, recolours, refilters.
  std::size_t edit(const std::vector<std::uint32_t>& points, const annotation::LabelChange& change, const QString& description);
  /// The labels' change for the current class / instance (Ctrl: erase) and its description.
  [[nodiscard]] annotation::LabelChange currentChange(bool erase) const;
  [[nodiscard]] QString changeDescription(const annotation::LabelChange& change, const QString& what) const;
  /// Points hidden by the visibility filter get NaN positions in shown_; the view rebuilds.
  void applyVisibility();
  [[nodiscard]] bool hidden(std::size_t point) const;
  /// The shown point nearest the cursor (device pixels) within a few pixels; a status line when none.
  std::optional<std::uint32_t> pointUnderCursor(QPointF position, bool visibleOnly);
  /// Per-point parts (suggestions', the cloud's "part" field, or computed now).
  const std::vector<std::int32_t>& parts();
  void rebuildReview();
  void showReviewItem();
  void clearHighlight();
  void updateReviewState();
  void editClasses();
  /// Resets per-cloud state (suggestions, parts, filler, review) when a new cloud is annotated.
  void resetCloudState();
  /// Applies the current class / instance (Ctrl: erase) to strokePoints_ as one edit.
  void applySelection(Qt::KeyboardModifiers modifiers, const QString& what);
  /// Undo (back) or redo one edit and recolour the points it touched.
  bool step(bool back);
  void recolor(const std::vector<std::uint32_t>& points);
  void recolorAll();
  void updateState();
  /// After a successful save: not modified, no recovery files, a log line.
  void savedTo(const std::filesystem::path& path, const QString& what);
  [[nodiscard]] core::Rgb8 colorOf(std::size_t point) const;
  /// A labelled point's colour: its class's, or (a class with instances) its instance's.
  [[nodiscard]] core::Rgb8 labelColor(std::uint16_t classId, std::uint16_t instance) const;
  /// After the labels of `points` changed (`changed` of them; a log line with `description` when
  /// not empty): recolours them, tells listeners, refilters, updates the actions.
  void labelsEdited(const std::vector<std::uint32_t>& points, std::size_t changed, const QString& description);

  QMainWindow* window_;
  PointCloudView* view_;
  QDockWidget* dock_ = nullptr;
  QCheckBox* enabled_ = nullptr;
  QComboBox* class_ = nullptr;
  QSpinBox* instance_ = nullptr;
  QPushButton* newInstance_ = nullptr;
  QComboBox* tool_ = nullptr;
  QComboBox* show_ = nullptr;
  QSpinBox* mergeFrom_ = nullptr;
  QComboBox* reviewKind_ = nullptr;
  QLabel* reviewStatus_ = nullptr;
  QPushButton* reviewPrev_ = nullptr;
  QPushButton* reviewNext_ = nullptr;
  QPushButton* accept_ = nullptr;
  QPushButton* acceptAll_ = nullptr;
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
  std::optional<core::PointLabels> suggestions_;
  std::vector<std::int32_t> parts_;  ///< per point; empty until known
  std::vector<std::int32_t> suggestionParts_;  ///< the suggestions' parts (kept across begin())
  std::unique_ptr<annotation::RegionFiller> filler_;
  std::vector<annotation::ReviewItem> review_;
  int reviewIndex_ = -1;
  std::vector<std::uint32_t> highlighted_;
  QString suggestionOrigin_;
  double lastStrokeMs_ = 0.0;
  std::filesystem::path recoveryDirectory_;
  QTimer* autosave_ = nullptr;
  std::size_t autosavedEdits_ = static_cast<std::size_t>(-1);  ///< document state last autosaved
};

}  // namespace pomeseg::widgets
