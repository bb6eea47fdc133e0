#include "engine/annotation/label_document.h"

#include <algorithm>
#include <set>

namespace pomeseg::annotation {

LabelDocument::LabelDocument(core::PointLabels labels, std::size_t maxHistoryPoints)
    : labels_(std::move(labels)), maxHistoryPoints_(maxHistoryPoints) {
  if (labels_.instances.size() != labels_.classes.size()) {
    labels_.instances.resize(labels_.classes.size(), 0);
  }
}

std::size_t LabelDocument::apply(const std::vector<std::uint32_t>& points, const LabelChange& change,
                                 std::string description) {
  return applyEach({{points, change}}, std::move(description));
}

std::size_t LabelDocument::applyEach(const std::vector<std::pair<std::vector<std::uint32_t>, LabelChange>>& changes,
                                     std::string description) {
  Edit edit;
  edit.description = std::move(description);
  const std::size_t n = labels_.size();
  for (const auto& [points, change] : changes) {
    for (const std::uint32_t p : points) {
      if (p >= n) {
        continue;
      }
      const std::uint16_t c = change.classId.value_or(labels_.classes[p]);
      const std::uint16_t i = change.instance.value_or(labels_.instances[p]);
      if (c == labels_.classes[p] && i == labels_.instances[p]) {
        continue;
      }
      edit.points.push_back(p);
      edit.oldClass.push_back(labels_.classes[p]);
      edit.oldInstance.push_back(labels_.instances[p]);
      edit.newClass.push_back(c);
      edit.newInstance.push_back(i);
      labels_.classes[p] = c;  // a point listed twice is recorded twice; undo replays in reverse, so that is exact
      labels_.instances[p] = i;
    }
  }
  const std::size_t changed = edit.points.size();
  if (changed > 0) {
    record(std::move(edit));
  }
  return changed;
}

std::size_t LabelDocument::mergeInstances(std::uint16_t from, std::uint16_t into) {
  if (from == into || from == 0) {
    return 0;
  }
  const std::vector<std::uint32_t> points = pointsOfInstance(from);
  const std::vector<std::uint32_t> target = pointsOfInstance(into);
  LabelChange change;
  change.instance = into;
  if (!target.empty()) {
    change.classId = labels_.classes[target.front()];
  }
  return apply(points, change, "merge instance " + std::to_string(from) + " into " + std::to_string(into));
}

std::uint16_t LabelDocument::newInstanceId() const {
  const std::vector<std::uint16_t> ids = newInstanceIds(1);
  return ids.empty() ? std::uint16_t{0} : ids.front();  // 0: all 65535 in use
}

std::vector<std::uint16_t> LabelDocument::newInstanceIds(std::size_t count) const {
  std::vector<bool> used(65536, false);
  for (const std::uint16_t i : labels_.instances) {
    used[i] = true;
  }
  std::vector<std::uint16_t> ids;
  for (std::size_t id = 1; id < used.size() && ids.size() < count; ++id) {
    if (!used[id]) {
      ids.push_back(static_cast<std::uint16_t>(id));
    }
  }
  return ids;
}

std::vector<std::uint32_t> LabelDocument::pointsOfInstance(std::uint16_t instance) const {
  std::vector<std::uint32_t> out;
  for (std::size_t p = 0; p < labels_.instances.size(); ++p) {
    if (labels_.instances[p] == instance) {
      out.push_back(static_cast<std::uint32_t>(p));
    }
  }
  return out;
}

void LabelDocument::record(Edit edit) {
  if (savedAt_ > done_) {
    savedAt_ = static_cast<std::size_t>(-1);  // the saved state is in the discarded redo branch
  }
  for (std::size_t k = done_; k < history_.size(); ++k) {
    historyPoints_ -= history_[k].points.size();
  }
  history_.resize(done_);
  historyPoints_ += edit.points.size();
  history_.push_back(std::move(edit));
  ++done_;
  ++changes_;
  trimHistory();
}

void LabelDocument::trimHistory() {
  std::size_t drop = 0;
  while (historyPoints_ > maxHistoryPoints_ && drop + 1 < history_.size()) {
    historyPoints_ -= history_[drop].points.size();
    ++drop;
  }
  if (drop > 0) {
    history_.erase(history_.begin(), history_.begin() + static_cast<std::ptrdiff_t>(drop));
    done_ -= drop;
    savedAt_ =
        savedAt_ >= drop && savedAt_ != static_cast<std::size_t>(-1) ? savedAt_ - drop : static_cast<std::size_t>(-1);
  }
}

std::string LabelDocument::undoText() const {
  return canUndo() ? history_[done_ - 1].description : std::string();
}

std::string LabelDocument::redoText() const {
  return canRedo() ? history_[done_].description : std::string();
}

const std::vector<std::uint32_t>& LabelDocument::undoPoints() const {
  static const std::vector<std::uint32_t> none;
  return canUndo() ? history_[done_ - 1].points : none;
}

const std::vector<std::uint32_t>& LabelDocument::redoPoints() const {
  static const std::vector<std::uint32_t> none;
  return canRedo() ? history_[done_].points : none;
}

bool LabelDocument::undo() {
  if (!canUndo()) {
    return false;
  }
  const Edit& e = history_[--done_];
  ++changes_;
  for (std::size_t k = e.points.size(); k-- > 0;) {
    labels_.classes[e.points[k]] = e.oldClass[k];
    labels_.instances[e.points[k]] = e.oldInstance[k];
  }
  return true;
}

bool LabelDocument::redo() {
  if (!canRedo()) {
    return false;
  }
  const Edit& e = history_[done_++];
  ++changes_;
  for (std::size_t k = 0; k < e.points.size(); ++k) {
    labels_.classes[e.points[k]] = e.newClass[k];
    labels_.instances[e.points[k]] = e.newInstance[k];
  }
  return true;
}

}  // namespace pomeseg::annotation
