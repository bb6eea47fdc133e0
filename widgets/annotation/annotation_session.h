/// @brief AnnotationSession: the labels being edited and every annotation setting, without a widget — what the
/// Annotate dock mirrors and the view's tools change.
#pragma once

#include "engine/annotation/label_document.h"
#include "engine/annotation/region_fill.h"
#include "engine/annotation/review.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace pomeseg::widgets {

/// One cloud being labelled: the cloud as opened (`source`), its labels with their undo history, a display copy
/// (`shown`: each labelled point in its class colour — apples per instance — and points the visibility filter
/// hides at NaN), the suggestions (a segmentation's point estimate with each part's entropy) and their review,
/// and the settings: class table, current class and instance, tool, brush radius, only-visible, visibility,
/// review kind. Every edit (stroke, fill, merge, split, accepted suggestion) is one undoable edit of the
/// document. Files: labels (.pcd / .ply / .label / .json), label imports, annotation projects.
///
/// It knows no widget and no view: what changed is told by signals — shownChanged() when the display copy must be
/// shown again as a whole (begin, the visibility filter, an import), colorsChanged(points) when only those
/// points' colours changed, reviewItemShown() when the review moves to an item (the view frames it),
/// stateChanged() for anything the panel mirrors. Errors are returned as one line ("" on success; see
/// docs/architecture.md, "Errors").
///
/// Threading: GUI thread only (one thread; its signals are direct). Supervoxels of a cloud without a "part" field
/// are computed on the calling thread at the first supervoxel fill or parts review (once per cloud). A region fill
/// on a cloud above backgroundFillAbove() points floods on QtConcurrent's pool (over a copy of the labels and the
/// immutable RegionFiller) and is applied on the GUI thread when it ends (fillFinished).
class AnnotationSession : public QObject {
  Q_OBJECT

 public:
  enum class Tool { Brush, Box, Lasso, SupervoxelFill, RegionFill, Pick };
  enum class Visibility { All, HideLabelled, OnlyCurrentClass };
  enum class ReviewKind { Objects, Parts };

  explicit AnnotationSession(QObject* parent = nullptr);
  ~AnnotationSession() override;

  // ---- the cloud ----------------------------------------------------------------------------------------------
  /// Starts annotating `cloud` with `labels` (unlabelled when absent or of another size). Without labels, when
  /// `cloud` is the display copy of this session (the view still shows it), annotating resumes with its labels and
  /// undo history. The problem ("" when annotating): nothing to annotate.
  [[nodiscard]] QString begin(const std::shared_ptr<const core::PointCloud>& cloud,
                              std::optional<core::PointLabels> labels = std::nullopt);
  /// Stops annotating; hidden points come back into the display copy (the filter applies again on resume).
  void end();
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const annotation::LabelDocument& document() const { return document_; }
  [[nodiscard]] const std::shared_ptr<const core::PointCloud>& source() const { return source_; }
  [[nodiscard]] std::shared_ptr<const core::PointCloud> shown() const { return shown_; }
  /// The document was replaced (a new cloud, an import, a project): its edit counter starts again.
  [[nodiscard]] std::size_t documentGeneration() const { return generation_; }

  // ---- settings -----------------------------------------------------------------------------------------------
  [[nodiscard]] const core::ClassTable& classes() const { return table_; }
  /// Replaces the class list; refused when the table is unusable or the labels being edited use a class it lacks.
  [[nodiscard]] QString setClassTable(core::ClassTable table);
  void setCurrentClass(std::uint16_t id);
  void setCurrentInstance(std::uint16_t instance);
  [[nodiscard]] std::uint16_t currentClass() const { return currentClass_; }
  [[nodiscard]] std::uint16_t currentInstance() const { return currentInstance_; }
  /// The current instance becomes the smallest free id.
  void newInstance();
  void setTool(Tool tool);
  [[nodiscard]] Tool tool() const { return tool_; }
  void setBrushRadius(int pixels);
  [[nodiscard]] int brushRadius() const { return brushRadius_; }
  void setVisibleOnly(bool on);
  [[nodiscard]] bool visibleOnly() const { return visibleOnly_; }
  void setVisibility(Visibility visibility);
  [[nodiscard]] Visibility visibility() const { return visibility_; }
  /// A point the visibility filter hides (it cannot be selected either).
  [[nodiscard]] bool hidden(std::size_t point) const;

  // ---- edits --------------------------------------------------------------------------------------------------
  /// The current class and instance (erase: unlabelled) on `points`, as one edit named after `what` ("brush", …).
  /// Points changed.
  std::size_t label(const std::vector<std::uint32_t>& points, bool erase, const QString& what);
  /// Shows `points` in the colour a label() would give them (a brush stroke while the button is held); the next
  /// edit or undo recolours them.
  void preview(const std::vector<std::uint32_t>& points, bool erase);
  /// Supervoxel fill (the seed's part) or region fill (the points connected to the seed that carry its label)
  /// from point `seed`, with the current class and instance (erase: unlabelled). Hidden points stay. Points changed.
  /// A region fill on a cloud above backgroundFillAbove() points runs on a worker (a flood over most of a 1M-point
  /// cloud takes about a second): it returns 0 at once, and fillFinished(changed) tells when the edit is applied.
  /// It is dropped (fillFinished(0), a status line) when the labels or the cloud changed meanwhile. No fill starts
  /// while one runs.
  std::size_t fill(std::uint32_t seed, bool region, bool erase);
  [[nodiscard]] bool fillRunning() const { return pendingFill_.has_value(); }
  [[nodiscard]] std::size_t backgroundFillAbove() const { return backgroundFillAbove_; }
  void setBackgroundFillAbove(std::size_t points) { backgroundFillAbove_ = points; }
  /// Eyedropper: the current class and instance become those of `point`.
  bool pick(std::uint32_t point);
  /// Instance `from` joins `into` (one edit); split divides `instance` in two (2-means on the positions), the far
  /// half getting a new id. Points changed.
  std::size_t mergeInstance(std::uint16_t from, std::uint16_t into);
  std::size_t splitInstance(std::uint16_t instance);
  bool undo();
  bool redo();
  /// Whether the first supervoxel fill or parts review will compute supervoxels (which takes a moment).
  [[nodiscard]] bool partsKnown() const;

  // ---- suggestions and their review ---------------------------------------------------------------------------
  /// Suggested labels for the cloud (same size), each point's part (may be empty), where they come from.
  [[nodiscard]] QString setSuggestions(core::PointLabels suggestions, std::vector<std::int32_t> pointPart,
                                       const QString& origin);
  [[nodiscard]] bool hasSuggestions() const { return suggestions_.has_value(); }
  [[nodiscard]] const QString& suggestionOrigin() const { return suggestionOrigin_; }
  void setReviewKind(ReviewKind kind);
  [[nodiscard]] ReviewKind reviewKind() const { return reviewKind_; }
  [[nodiscard]] const std::vector<annotation::ReviewItem>& reviewItems() const { return review_; }
  [[nodiscard]] int reviewIndex() const { return reviewIndex_; }
  /// Goes to the next / previous item (highlighted; reviewItemShown is emitted); false at the end.
  bool reviewNext();
  bool reviewPrevious();
  /// The current item: an object becomes a new instance of its suggested class; a part gets the current class and
  /// instance. Then goes to the next item. Points changed.
  std::size_t acceptReviewItem();
  /// Every suggested object not yet labelled becomes an instance (one edit). Points changed.
  std::size_t acceptAllObjects();

  // ---- files --------------------------------------------------------------------------------------------------
  /// Writes the labels: .pcd / .ply (labelled cloud), .label (SemanticKITTI, with .bin beside), .json (apples.json of
  /// the labelled apples).
  [[nodiscard]] QString save(const std::filesystem::path& path);
  /// Labels for the cloud from a labelled .pcd / .ply of the same points or a .label; a run folder's point estimate
  /// becomes suggestions. Nothing changes on error.
  [[nodiscard]] QString importLabels(const std::filesystem::path& path);
  /// Suggestions for the cloud from a labelled .pcd / .ply of the same points (e.g. `transfer-labels` output, whose
  /// entropy orders the review), reviewed and accepted like a run's point estimate. Nothing changes on error.
  [[nodiscard]] QString importSuggestions(const std::filesystem::path& path);
  /// An annotation project (*.pomeseg: the cloud, labels, class table, suggestions); `source` names what was
  /// annotated when the suggestions do not.
  [[nodiscard]] QString saveProject(const std::filesystem::path& path, const QString& source);
  /// Reads a project and annotates its cloud (the work open so far stays on error).
  [[nodiscard]] QString openProject(const std::filesystem::path& path);

  // ---- what the panel shows -----------------------------------------------------------------------------------
  /// "N of M points labelled (unsaved). Left drag: brush; …" or the last message (nothing to annotate, no point
  /// under the cursor, …).
  [[nodiscard]] const QString& status() const { return status_; }
  [[nodiscard]] QString reviewStatus() const;
  /// Sets the status line (the tools' messages).
  void setStatus(const QString& text);
  [[nodiscard]] std::size_t hiddenPoints() const { return hiddenPoints_; }
  /// A labelled point's colour: its class's, or (a class with instances) its instance's.
  [[nodiscard]] core::Rgb8 labelColor(std::uint16_t classId, std::uint16_t instance) const;

 signals:
  void shownChanged();
  void colorsChanged(const std::vector<std::uint32_t>& points);
  /// The review went to an item: its centroid and how far its points reach from it (m).
  void reviewItemShown(const Eigen::Vector3f& centroid, float extent);
  void stateChanged();
  void classTableChanged();
  void logLine(const QString& line);
  void labelsChanged();
  /// A background region fill ended: the points it changed (0 when dropped).
  void fillFinished(std::size_t changed);

 private:
  /// What a background region fill's worker hands back: its flood, and the filler it built (kept for the next fill).
  struct BackgroundFill {
    std::shared_ptr<const annotation::RegionFiller> filler;
    std::vector<std::uint32_t> points;
  };
  /// What the fill started from: applied only onto the same document, unchanged since.
  struct PendingFill {
    std::size_t generation = 0;
    std::size_t edits = 0;
    annotation::LabelChange change;
  };
  void startBackgroundFill(std::uint32_t seed, bool erase);
  void finishBackgroundFill();
  /// Applies a fill's points (hidden points left out) as one edit.
  std::size_t applyFill(std::vector<std::uint32_t> points, const annotation::LabelChange& change, bool region);
  /// Applies `change` to `points` as one edit named `description`, recolours, refilters.
  std::size_t edit(const std::vector<std::uint32_t>& points, const annotation::LabelChange& change,
                   const QString& description);
  /// After the labels of `points` changed (`changed` of them; a log line with `description` when not empty).
  void labelsEdited(const std::vector<std::uint32_t>& points, std::size_t changed, const QString& description);
  [[nodiscard]] annotation::LabelChange currentChange(bool erase) const;
  [[nodiscard]] QString changeDescription(const annotation::LabelChange& change, const QString& what) const;
  /// Undo (back) or redo one edit and recolour the points it touched.
  bool step(bool back);
  /// Hidden points get NaN positions in the display copy; shownChanged follows.
  void applyVisibility();
  /// Per-point parts (suggestions', the cloud's "part" field, or computed now).
  const std::vector<std::int32_t>& parts();
  void rebuildReview();
  void showReviewItem();
  void clearHighlight();
  /// Resets per-cloud state (parts, filler, review) when a new cloud is annotated.
  void resetCloudState();
  void replaceDocument(core::PointLabels labels);
  void recolor(const std::vector<std::uint32_t>& points);
  void recolorAll();
  [[nodiscard]] core::Rgb8 colorOf(std::size_t point) const;
  void updateStatus();

  core::ClassTable table_ = core::ClassTable::standard();
  /// Instance colours: the categorical palette without the table's colours and the review highlight (refreshed with
  /// the table).
  std::vector<core::Rgb8> instanceColors_ = instancePalette(table_);
  [[nodiscard]] static std::vector<core::Rgb8> instancePalette(const core::ClassTable& table);
  std::uint16_t currentClass_ = 1;
  std::uint16_t currentInstance_ = 0;
  Tool tool_ = Tool::Brush;
  int brushRadius_ = 20;
  bool visibleOnly_ = true;
  Visibility visibility_ = Visibility::All;
  ReviewKind reviewKind_ = ReviewKind::Objects;

  annotation::LabelDocument document_;
  std::size_t generation_ = 0;
  std::shared_ptr<const core::PointCloud> source_;  ///< the cloud as opened (its own colours)
  std::shared_ptr<core::PointCloud> shown_;         ///< the same points coloured by label (the view shows it)
  bool active_ = false;
  std::optional<core::PointLabels> suggestions_;
  std::vector<std::int32_t> parts_;            ///< per point; empty until known
  std::vector<std::int32_t> suggestionParts_;  ///< the suggestions' parts (kept across begin())
  QString suggestionOrigin_;
  std::shared_ptr<const annotation::RegionFiller> filler_;  ///< shared with a running background fill
  QFutureWatcher<BackgroundFill> backgroundFill_;
  std::optional<PendingFill> pendingFill_;
  std::size_t backgroundFillAbove_ = 200'000;
  std::vector<annotation::ReviewItem> review_;
  int reviewIndex_ = -1;
  bool reviewAtEnd_ = false;  ///< the last reviewNext() found no more items
  std::vector<std::uint32_t> highlighted_;
  QString status_;
  std::size_t hiddenPoints_ = 0;
};

/// The tool's name as menus, the dock and the status line show it ("Brush", "Supervoxel fill", …).
[[nodiscard]] QString toolName(AnnotationSession::Tool tool);
/// Every tool, in the order of the dock's list.
[[nodiscard]] const std::vector<AnnotationSession::Tool>& allTools();

}  // namespace pomeseg::widgets
