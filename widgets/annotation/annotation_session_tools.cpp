// AnnotationSession: the click tools' edits (supervoxel and region fill, pick), instance merge and split, the
// visibility filter (hide labelled / only one class) and the parts the fills use.
#include "engine/annotation/instance_split.h"
#include "widgets/annotation/annotation_session.h"

#include <QElapsedTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <limits>

namespace pomeseg::widgets {

void AnnotationSession::resetCloudState() {
  clearHighlight();
  parts_.clear();
  filler_.reset();
  review_.clear();
  reviewIndex_ = -1;
}

void AnnotationSession::setVisibility(Visibility visibility) {
  if (visibility == visibility_) {
    return;
  }
  visibility_ = visibility;
  if (active_) {
    applyVisibility();
  }
  updateStatus();
}

bool AnnotationSession::hidden(std::size_t point) const {
  const std::uint16_t cls = document_.labels().classes[point];
  switch (visibility_) {
    case Visibility::HideLabelled:
      return cls != 0;
    case Visibility::OnlyCurrentClass:
      return cls != currentClass_;
    case Visibility::All:
      break;
  }
  return false;
}

void AnnotationSession::applyVisibility() {
  if (!active_) {
    return;
  }
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  hiddenPoints_ = 0;
  for (std::size_t i = 0; i < shown_->size(); ++i) {
    const bool hide = hidden(i);
    shown_->points[i] = hide ? Eigen::Vector3f(kNaN, kNaN, kNaN) : source_->points[i];
    hiddenPoints_ += hide ? 1 : 0;
  }
  emit shownChanged();
}

bool AnnotationSession::partsKnown() const {
  return source_ && (parts_.size() == source_->size() || source_->field("part") != nullptr);
}

const std::vector<std::int32_t>& AnnotationSession::parts() {
  if (parts_.size() == source_->size()) {
    return parts_;
  }
  if (auto field = annotation::partsField(*source_)) {
    parts_ = std::move(*field);
    return parts_;
  }
  QElapsedTimer timer;
  timer.start();
  try {
    parts_ = annotation::supervoxelsOf(*source_);
  } catch (const std::exception& e) {
    emit logLine(tr("Supervoxels failed: %1").arg(QString::fromUtf8(e.what())));
    parts_.assign(source_->size(), -1);
  }
  const auto top = parts_.empty() ? -1 : *std::max_element(parts_.begin(), parts_.end());
  emit logLine(
      tr("%n supervoxel(s) computed for the fill in %1 ms", nullptr, static_cast<int>(top + 1)).arg(timer.elapsed()));
  return parts_;
}

std::size_t AnnotationSession::fill(std::uint32_t seed, bool region, bool erase) {
  if (!active_ || seed >= source_->size()) {
    return 0;
  }
  if (fillRunning()) {
    setStatus(tr("A region fill is still running."));
    return 0;
  }
  if (region && source_->size() > backgroundFillAbove_) {
    startBackgroundFill(seed, erase);
    return 0;
  }
  std::vector<std::uint32_t> points;
  if (!region) {
    points = annotation::partRegion(parts(), seed);
  } else {
    if (!filler_) {
      filler_ = std::make_shared<const annotation::RegionFiller>(*source_);
    }
    points = filler_->fill(seed, document_.labels());
  }
  return applyFill(std::move(points), currentChange(erase), region);
}

std::size_t AnnotationSession::applyFill(std::vector<std::uint32_t> points, const annotation::LabelChange& change,
                                         bool region) {
  std::erase_if(points, [this](std::uint32_t i) { return !shown_->points[i].allFinite(); });  // hidden points stay
  return edit(points, change, changeDescription(change, region ? tr("region fill") : tr("supervoxel fill")));
}

void AnnotationSession::startBackgroundFill(std::uint32_t seed, bool erase) {
  pendingFill_ = PendingFill{generation_, document_.edits(), currentChange(erase)};
  backgroundFill_.setFuture(
      QtConcurrent::run([filler = filler_, source = source_, labels = document_.labels(), seed]() {
        BackgroundFill out;
        out.filler = filler ? filler : std::make_shared<const annotation::RegionFiller>(*source);
        out.points = out.filler->fill(seed, labels);
        return out;
      }));
  setStatus(tr("Region fill running…"));
}

void AnnotationSession::finishBackgroundFill() {
  if (!pendingFill_) {
    return;
  }
  const PendingFill pending = *std::exchange(pendingFill_, std::nullopt);
  BackgroundFill result = backgroundFill_.result();
  if (!active_ || pending.generation != generation_) {
    setStatus(active_ ? tr("Region fill dropped: another cloud is being annotated.")
                      : tr("Region fill dropped: annotating ended while it ran."));
    emit fillFinished(0);
    return;
  }
  filler_ = std::move(result.filler);  // the same cloud: the next fill reuses its kd-tree
  if (document_.edits() != pending.edits) {
    setStatus(tr("Region fill dropped: the labels changed while it ran. Click again."));
    emit fillFinished(0);
    return;
  }
  const std::size_t changed = applyFill(std::move(result.points), pending.change, true);
  emit fillFinished(changed);
}

bool AnnotationSession::pick(std::uint32_t point) {
  if (!active_ || point >= document_.size()) {
    return false;
  }
  const std::uint16_t cls = document_.labels().classes[point];
  const std::uint16_t instance = document_.labels().instances[point];
  if (cls != 0) {
    setCurrentClass(cls);
  }
  setCurrentInstance(instance);
  const core::ClassTable::Entry* e = table_.find(cls);
  emit logLine(tr("Picked point %1: %2, instance %3")
                   .arg(point)
                   .arg(e != nullptr ? QString::fromStdString(e->name) : QString::number(cls))
                   .arg(instance));
  return true;
}

std::size_t AnnotationSession::mergeInstance(std::uint16_t from, std::uint16_t into) {
  if (!active_ || from == 0 || into == 0 || from == into) {
    setStatus(tr("Merge needs two different instances (not 0)."));
    return 0;
  }
  const std::vector<std::uint32_t> points = document_.pointsOfInstance(from);
  if (points.empty()) {
    setStatus(tr("Instance %1 has no points.").arg(from));
    return 0;
  }
  clearHighlight();
  const std::size_t changed = document_.mergeInstances(from, into);
  labelsEdited(points, changed, tr("merge instance %1 into %2").arg(from).arg(into));
  return changed;
}

std::size_t AnnotationSession::splitInstance(std::uint16_t instance) {
  if (!active_ || instance == 0) {
    setStatus(tr("Choose the instance to split (not 0)."));
    return 0;
  }
  const std::vector<std::uint32_t> far = annotation::splitInTwo(*source_, document_.pointsOfInstance(instance));
  if (far.empty()) {
    setStatus(tr("Instance %1 cannot be split (too few points).").arg(instance));
    return 0;
  }
  const std::uint16_t id = document_.newInstanceId();
  annotation::LabelChange change;
  change.instance = id;
  return edit(far, change, tr("split instance %1: part to %2").arg(instance).arg(id));
}

}  // namespace pomeseg::widgets
