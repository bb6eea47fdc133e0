// AnnotationSession: suggestions (a segmentation's point estimate), the review walk from the highest association
// entropy down, accepting suggested objects and parts.
#include "engine/core/color_map.h"
#include "engine/io/label_files.h"
#include "widgets/annotation/annotation_session.h"

#include <algorithm>

namespace pomeseg::widgets {
namespace {

/// Parts below this entropy (bits) are certain enough to skip in the parts review.
constexpr double kMinPartEntropy = 0.01;

}  // namespace

QString AnnotationSession::setSuggestions(core::PointLabels suggestions, std::vector<std::int32_t> pointPart,
                                          const QString& origin) {
  if (suggestions.size() == 0) {
    suggestions_.reset();
    suggestionParts_.clear();
    if (active_) {
      clearHighlight();
      rebuildReview();
    }
    emit stateChanged();
    return {};
  }
  const std::size_t expected = active_ ? document_.size() : suggestions.size();
  if (const auto problem = io::labelProblem(suggestions, expected, table_)) {
    return QString::fromStdString(*problem);
  }
  if (!pointPart.empty() && pointPart.size() != suggestions.size()) {
    return tr("%1 part ids for %2 points").arg(pointPart.size()).arg(suggestions.size());
  }
  suggestions_ = std::move(suggestions);
  suggestionParts_ = std::move(pointPart);
  suggestionOrigin_ = origin;
  if (active_) {
    clearHighlight();
    parts_ = suggestionParts_;
    rebuildReview();
  }
  std::vector<char> seen(65536, 0);
  std::size_t objects = 0;
  for (const std::uint16_t i : suggestions_->instances) {
    objects += i != 0 && seen[i] == 0 ? 1 : 0;
    seen[i] = 1;
  }
  emit logLine(tr("Suggestions from %1: %n object(s); review them with ] / [ and accept with Y", nullptr,
                  static_cast<int>(objects))
                   .arg(origin));
  emit stateChanged();
  return {};
}

void AnnotationSession::setReviewKind(ReviewKind kind) {
  if (kind != reviewKind_) {
    reviewKind_ = kind;
    rebuildReview();
  }
}

void AnnotationSession::rebuildReview() {
  clearHighlight();
  review_.clear();
  reviewIndex_ = -1;
  reviewAtEnd_ = false;
  if (active_ && suggestions_ && suggestions_->size() == document_.size()) {
    review_ = reviewKind_ == ReviewKind::Objects
                  ? annotation::reviewObjects(*source_, *suggestions_)
                  : annotation::reviewParts(*source_, *suggestions_, parts(), kMinPartEntropy);
  }
  emit stateChanged();
}

bool AnnotationSession::reviewNext() {
  if (!active_ || reviewIndex_ + 1 >= static_cast<int>(review_.size())) {
    if (active_ && !review_.empty()) {
      reviewAtEnd_ = true;  // the status says so; the last item stays current
      emit stateChanged();
    }
    return false;
  }
  ++reviewIndex_;
  showReviewItem();
  return true;
}

bool AnnotationSession::reviewPrevious() {
  if (!active_ || reviewIndex_ <= 0 || review_.empty()) {
    return false;
  }
  --reviewIndex_;
  showReviewItem();
  return true;
}

void AnnotationSession::clearHighlight() {
  if (highlighted_.empty() || !active_) {
    highlighted_.clear();
    return;
  }
  const std::vector<std::uint32_t> points = std::move(highlighted_);
  highlighted_.clear();
  recolor(points);
}

void AnnotationSession::showReviewItem() {
  clearHighlight();
  reviewAtEnd_ = false;
  const annotation::ReviewItem& item = review_[static_cast<std::size_t>(reviewIndex_)];
  highlighted_ = item.points;
  float extent = 0.0F;
  for (const std::uint32_t p : highlighted_) {
    shown_->colors[p] = core::kHighlightColor;  // magenta: not the entropy map's yellow top, nor a class colour
    if (source_->points[p].allFinite()) {
      extent = std::max(extent, (source_->points[p] - item.centroid).norm());
    }
  }
  emit colorsChanged(highlighted_);
  emit reviewItemShown(item.centroid, extent);
  emit stateChanged();
}

std::size_t AnnotationSession::acceptReviewItem() {
  if (!active_ || reviewIndex_ < 0 || reviewIndex_ >= static_cast<int>(review_.size())) {
    return 0;
  }
  const annotation::ReviewItem item = review_[static_cast<std::size_t>(reviewIndex_)];
  std::size_t changed = 0;
  if (item.kind == annotation::ReviewItem::Kind::Object) {
    const core::ClassTable::Entry* e = table_.find(item.classId);
    const std::uint16_t id = e != nullptr && e->things ? document_.newInstanceId() : std::uint16_t{0};
    changed = edit(item.points, annotation::LabelChange{item.classId, id},
                   tr("accept object %1 (%2 bits) as %3 %4")
                       .arg(item.id)
                       .arg(item.entropy, 0, 'f', 2)
                       .arg(e != nullptr ? QString::fromStdString(e->name) : QString::number(item.classId))
                       .arg(id));
    if (id != 0) {
      setCurrentInstance(id);
    }
  } else {
    const annotation::LabelChange change = currentChange(false);
    changed = edit(item.points, change, changeDescription(change, tr("accept part %1").arg(item.id)));
  }
  if (!reviewNext()) {
    clearHighlight();
  }
  return changed;
}

std::size_t AnnotationSession::acceptAllObjects() {
  if (!active_ || !suggestions_) {
    return 0;
  }
  const std::vector<annotation::ReviewItem> objects = annotation::reviewObjects(*source_, *suggestions_);
  const auto& labels = document_.labels();
  std::vector<const annotation::ReviewItem*> accepted;
  std::size_t things = 0;
  for (const auto& object : objects) {
    // Objects already labelled (most of their points) are left as they are.
    const auto labelled = std::count_if(object.points.begin(), object.points.end(),
                                        [&](std::uint32_t p) { return labels.classes[p] != 0; });
    if (2 * static_cast<std::size_t>(labelled) <= object.points.size()) {
      accepted.push_back(&object);
      const core::ClassTable::Entry* e = table_.find(object.classId);
      things += e != nullptr && e->things ? 1 : 0;
    }
  }
  const std::vector<std::uint16_t> ids = document_.newInstanceIds(things);
  std::vector<std::pair<std::vector<std::uint32_t>, annotation::LabelChange>> changes;
  std::vector<std::uint32_t> touched;
  std::size_t nextId = 0;
  for (const annotation::ReviewItem* object : accepted) {
    const core::ClassTable::Entry* e = table_.find(object->classId);
    const std::uint16_t id = e != nullptr && e->things && nextId < ids.size() ? ids[nextId++] : std::uint16_t{0};
    changes.push_back({object->points, {object->classId, id}});
    touched.insert(touched.end(), object->points.begin(), object->points.end());
  }
  clearHighlight();
  const QString description = tr("accept %n suggested object(s)", nullptr, static_cast<int>(changes.size()));
  const std::size_t changed = document_.applyEach(changes, description.toStdString());
  labelsEdited(touched, changed, description);
  return changed;
}

QString AnnotationSession::reviewStatus() const {
  if (!suggestions_) {
    return tr("No suggestions: finish a scan, or import a run folder's segmentation.");
  }
  if (!active_) {
    return tr("Suggestions from %1; tick Annotate to review them.").arg(suggestionOrigin_);
  }
  if (review_.empty()) {
    return tr("Nothing to review.");
  }
  if (reviewIndex_ < 0) {
    return tr("%n item(s) to review, the most uncertain first: press ] to start.", nullptr,
              static_cast<int>(review_.size()));
  }
  if (reviewAtEnd_) {
    return tr("End of the review (%n item(s)).", nullptr, static_cast<int>(review_.size()));
  }
  const auto& item = review_[static_cast<std::size_t>(reviewIndex_)];
  return tr("%1 of %2: %3 %4, %5 bits, %6 points")
      .arg(reviewIndex_ + 1)
      .arg(review_.size())
      .arg(item.kind == annotation::ReviewItem::Kind::Object ? tr("object") : tr("part"))
      .arg(item.id)
      .arg(item.entropy, 0, 'f', 2)
      .arg(item.points.size());
}

}  // namespace pomeseg::widgets
