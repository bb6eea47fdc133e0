// AnnotationSupervisor: the click tools (supervoxel fill, region fill, pick), instance merge and
// split, and the visibility filter (hide labelled / only one class).
#include "widgets/annotation/annotation_supervisor.h"

#include "widgets/view/point_cloud_view.h"

#include "engine/annotation/instance_split.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QSpinBox>

#include <limits>

namespace pomeseg::widgets {
namespace {

/// How far from the cursor (logical pixels) a click finds its point.
constexpr float kClickRadius = 8.0F;

}  // namespace

void AnnotationSupervisor::resetCloudState() {
  clearHighlight();
  parts_.clear();
  filler_.reset();
  review_.clear();
  reviewIndex_ = -1;
}

AnnotationSupervisor::Visibility AnnotationSupervisor::visibility() const {
  return static_cast<Visibility>(std::max(0, show_->currentIndex()));
}

void AnnotationSupervisor::setVisibility(Visibility visibility) { show_->setCurrentIndex(static_cast<int>(visibility)); }

bool AnnotationSupervisor::hidden(std::size_t point) const {
  const std::uint16_t cls = document_.labels().classes[point];
  switch (visibility()) {
    case Visibility::HideLabelled:
      return cls != 0;
    case Visibility::OnlyCurrentClass:
      return cls != currentClass();
    case Visibility::All:
      break;
  }
  return false;
}

void AnnotationSupervisor::applyVisibility() {
  if (!active_) {
    return;
  }
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::size_t hiddenPoints = 0;
  for (std::size_t i = 0; i < shown_->size(); ++i) {
    const bool hide = hidden(i);
    shown_->points[i] = hide ? Eigen::Vector3f(kNaN, kNaN, kNaN) : source_->points[i];
    hiddenPoints += hide ? 1 : 0;
  }
  view_->updateCloud(shown_);
  if (visibility() != Visibility::All) {
    status_->setToolTip(tr("%n point(s) hidden", nullptr, static_cast<int>(hiddenPoints)));
  }
}

const std::vector<std::int32_t>& AnnotationSupervisor::parts() {
  if (parts_.size() == source_->size()) {
    return parts_;
  }
  if (auto field = annotation::partsField(*source_)) {
    parts_ = std::move(*field);
    return parts_;
  }
  QApplication::setOverrideCursor(Qt::WaitCursor);
  QElapsedTimer timer;
  timer.start();
  try {
    parts_ = annotation::supervoxelsOf(*source_);
  } catch (const std::exception& e) {
    emit logLine(tr("Supervoxels failed: %1").arg(QString::fromUtf8(e.what())));
    parts_.assign(source_->size(), -1);
  }
  QApplication::restoreOverrideCursor();
  const auto top = parts_.empty() ? -1 : *std::max_element(parts_.begin(), parts_.end());
  emit logLine(tr("%n supervoxel(s) computed for the fill in %1 ms", nullptr, static_cast<int>(top + 1))
                   .arg(timer.elapsed()));
  return parts_;
}

std::optional<std::uint32_t> AnnotationSupervisor::pointUnderCursor(QPointF position, bool visibleOnly) {
  annotation::SelectionOptions options;
  options.visibleOnly = visibleOnly;
  const annotation::DepthImage depth = visibleOnly ? view_->depthImage() : annotation::DepthImage{};
  const auto point = annotation::pointAtScreen(*shown_, view_->screenProjection(),
                                               {static_cast<float>(position.x()), static_cast<float>(position.y())},
                                               kClickRadius * static_cast<float>(view_->devicePixelRatioF()), options, &depth);
  if (!point) {
    status_->setText(tr("No point under the cursor."));
  }
  return point;
}

std::size_t AnnotationSupervisor::fillAt(QPointF position, Qt::KeyboardModifiers modifiers) {
  if (!active_) {
    return 0;
  }
  const bool supervoxel = static_cast<Tool>(tool_->currentIndex()) != Tool::RegionFill;
  const auto seed = pointUnderCursor(position, visibleOnly_->isChecked() && !(modifiers & Qt::ShiftModifier));
  if (!seed) {
    return 0;
  }
  std::vector<std::uint32_t> region;
  if (supervoxel) {
    region = annotation::partRegion(parts(), *seed);
  } else {
    if (!filler_) {
      filler_ = std::make_unique<annotation::RegionFiller>(*source_);
    }
    region = filler_->fill(*seed, document_.labels());
  }
  std::erase_if(region, [this](std::uint32_t i) { return !shown_->points[i].allFinite(); });  // hidden points stay
  const annotation::LabelChange change = currentChange((modifiers & Qt::ControlModifier) != 0);
  return edit(region, change, changeDescription(change, supervoxel ? tr("supervoxel fill") : tr("region fill")));
}

bool AnnotationSupervisor::pickAt(QPointF position) {
  if (!active_) {
    return false;
  }
  const auto seed = pointUnderCursor(position, visibleOnly_->isChecked());
  if (!seed) {
    return false;
  }
  const std::uint16_t cls = document_.labels().classes[*seed];
  const std::uint16_t instance = document_.labels().instances[*seed];
  if (cls != 0) {
    setCurrentClass(cls);
  }
  setCurrentInstance(instance);
  const core::ClassTable::Entry* e = table_.find(cls);
  emit logLine(tr("Picked point %1: %2, instance %3")
                   .arg(*seed)
                   .arg(e != nullptr ? QString::fromStdString(e->name) : QString::number(cls))
                   .arg(instance));
  return true;
}

std::size_t AnnotationSupervisor::mergeInstance(std::uint16_t from, std::uint16_t into) {
  if (!active_ || from == 0 || into == 0 || from == into) {
    status_->setText(tr("Merge needs two different instances (not 0)."));
    return 0;
  }
  const std::vector<std::uint32_t> points = document_.pointsOfInstance(from);
  if (points.empty()) {
    status_->setText(tr("Instance %1 has no points.").arg(from));
    return 0;
  }
  clearHighlight();
  const std::size_t changed = document_.mergeInstances(from, into);
  labelsEdited(points, changed, tr("merge instance %1 into %2").arg(from).arg(into));
  return changed;
}

std::size_t AnnotationSupervisor::splitInstance(std::uint16_t instance) {
  if (!active_ || instance == 0) {
    status_->setText(tr("Choose the instance to split (not 0)."));
    return 0;
  }
  const std::vector<std::uint32_t> far = annotation::splitInTwo(*source_, document_.pointsOfInstance(instance));
  if (far.empty()) {
    status_->setText(tr("Instance %1 cannot be split (too few points).").arg(instance));
    return 0;
  }
  const std::uint16_t id = document_.newInstanceId();
  annotation::LabelChange change;
  change.instance = id;
  const std::size_t changed = edit(far, change, tr("split instance %1: part to %2").arg(instance).arg(id));
  mergeFrom_->setValue(id);  // one click merges them back
  return changed;
}

}  // namespace pomeseg::widgets
