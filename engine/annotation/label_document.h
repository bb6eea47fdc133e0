/// @brief LabelDocument: per-point labels being edited, with undo / redo of every edit.
#pragma once

#include "engine/core/point_labels.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pomeseg::annotation {

/// What an edit sets on its points (an unset member is left as it is).
struct LabelChange {
  std::optional<std::uint16_t> classId;
  std::optional<std::uint16_t> instance;
};

/// The labels of one cloud and the history of edits. Every edit records the previous values of
/// exactly the points it changed, so undo / redo cost is proportional to the edit, not the cloud.
/// The history is bounded (`maxHistoryPoints` point records); the oldest edits drop out first.
///
/// Threading: a plain value; one thread edits it (the GUI thread), copies may go elsewhere.
class LabelDocument {
 public:
  explicit LabelDocument(core::PointLabels labels = {}, std::size_t maxHistoryPoints = 50'000'000);

  [[nodiscard]] const core::PointLabels& labels() const { return labels_; }
  [[nodiscard]] std::size_t size() const { return labels_.size(); }

  /// Sets `change` on `points` (indices; out-of-range ones are ignored) as one undoable edit
  /// named `description`. Returns the number of points whose labels changed (0: no edit recorded).
  std::size_t apply(const std::vector<std::uint32_t>& points, const LabelChange& change, std::string description);
  /// Several changes (each on its points, in order) as ONE undoable edit. Returns the number of
  /// point changes recorded.
  std::size_t applyEach(const std::vector<std::pair<std::vector<std::uint32_t>, LabelChange>>& changes,
                        std::string description);
  /// Gives every point of instance `from` the instance `into` (and `into`'s class) as one edit.
  std::size_t mergeInstances(std::uint16_t from, std::uint16_t into);
  /// The smallest instance id not in use (1 when none is).
  [[nodiscard]] std::uint16_t newInstanceId() const;
  /// The `count` smallest instance ids not in use, ascending (fewer when the ids run out).
  [[nodiscard]] std::vector<std::uint16_t> newInstanceIds(std::size_t count) const;
  /// The points with instance `instance`.
  [[nodiscard]] std::vector<std::uint32_t> pointsOfInstance(std::uint16_t instance) const;

  [[nodiscard]] bool canUndo() const { return done_ > 0; }
  [[nodiscard]] bool canRedo() const { return done_ < history_.size(); }
  /// The description of the edit undo() would revert / redo() would repeat ("" when none).
  [[nodiscard]] std::string undoText() const;
  [[nodiscard]] std::string redoText() const;
  /// The points the edit undo() would revert / redo() would repeat changes (empty when none;
  /// a point may be listed more than once).
  [[nodiscard]] const std::vector<std::uint32_t>& undoPoints() const;
  [[nodiscard]] const std::vector<std::uint32_t>& redoPoints() const;
  bool undo();
  bool redo();
  /// Edits since the document was last marked saved (undo past the save point counts too).
  [[nodiscard]] bool modified() const { return done_ != savedAt_; }
  /// A number that changes with every edit, undo and redo (autosave compares it).
  [[nodiscard]] std::size_t edits() const { return changes_; }
  void markSaved() { savedAt_ = done_; }

 private:
  struct Edit {
    std::string description;
    std::vector<std::uint32_t> points;
    std::vector<std::uint16_t> oldClass, oldInstance, newClass, newInstance;
  };
  void record(Edit edit);
  void trimHistory();

  core::PointLabels labels_;
  std::size_t maxHistoryPoints_;
  std::vector<Edit> history_;
  std::size_t done_ = 0;  ///< edits applied (history_[0..done_) ), the rest are redoable
  std::size_t savedAt_ = 0;
  std::size_t historyPoints_ = 0;
  std::size_t changes_ = 0;
};

}  // namespace pomeseg::annotation
