// AnnotationSession: the cloud, the settings, edits with undo / redo, colours and the status line (the tools,
// the review and the files are in annotation_session_{tools,review,files}.cpp).
#include "widgets/annotation/annotation_session.h"

#include "engine/core/color_map.h"
#include "engine/io/label_files.h"

#include <algorithm>

namespace pomeseg::widgets {

QString toolName(AnnotationSession::Tool tool) {
  switch (tool) {
    case AnnotationSession::Tool::Brush:
      return AnnotationSession::tr("Brush");
    case AnnotationSession::Tool::Box:
      return AnnotationSession::tr("Box");
    case AnnotationSession::Tool::Lasso:
      return AnnotationSession::tr("Lasso");
    case AnnotationSession::Tool::SupervoxelFill:
      return AnnotationSession::tr("Supervoxel fill");
    case AnnotationSession::Tool::RegionFill:
      return AnnotationSession::tr("Region fill");
    case AnnotationSession::Tool::Pick:
      return AnnotationSession::tr("Pick (eyedropper)");
  }
  return {};
}

const std::vector<AnnotationSession::Tool>& allTools() {
  using Tool = AnnotationSession::Tool;
  static const std::vector<Tool> tools{Tool::Brush,          Tool::Box,        Tool::Lasso,
                                       Tool::SupervoxelFill, Tool::RegionFill, Tool::Pick};
  return tools;
}

AnnotationSession::AnnotationSession(QObject* parent) : QObject(parent) {
  status_ = tr("Open a cloud or scan, then tick Annotate.");
  connect(&backgroundFill_, &QFutureWatcher<BackgroundFill>::finished, this, &AnnotationSession::finishBackgroundFill);
}

AnnotationSession::~AnnotationSession() = default;

QString AnnotationSession::begin(const std::shared_ptr<const core::PointCloud>& cloud,
                                 std::optional<core::PointLabels> labels) {
  if (!cloud || cloud->empty()) {
    setStatus(tr("Nothing to annotate: open a cloud or run a scan first."));
    return status_;
  }
  // The view still shows this session's cloud: annotating resumes with its labels and history.
  const bool resume = !labels && shown_ && cloud == shown_ && source_ && document_.size() == cloud->size();
  if (!resume) {
    const bool sameCloud = suggestions_ && suggestions_->size() == cloud->size();
    resetCloudState();  // fillers, parts and review belong to the previous cloud
    if (!sameCloud) {
      suggestions_.reset();
      suggestionParts_.clear();
    } else if (suggestionParts_.size() == cloud->size()) {
      parts_ = suggestionParts_;
    }
    source_ = cloud;
    shown_ = std::make_shared<core::PointCloud>(*cloud);
    if (!shown_->hasColors()) {
      shown_->colors.assign(shown_->size(), core::Rgb8{170, 170, 170});
    }
    active_ = true;
    replaceDocument(labels && labels->size() == cloud->size() ? std::move(*labels)
                                                              : core::PointLabels::unlabelled(cloud->size()));
  }
  active_ = true;
  if (visibility_ != Visibility::All) {
    applyVisibility();
  } else if (!resume) {
    emit shownChanged();
  }
  emit logLine(resume ? tr("Annotating again (%n point(s))", nullptr, static_cast<int>(cloud->size()))
                      : tr("Annotating %n point(s)", nullptr, static_cast<int>(cloud->size())));
  rebuildReview();
  updateStatus();
  return {};
}

void AnnotationSession::end() {
  if (!active_) {
    return;
  }
  clearHighlight();
  if (visibility_ != Visibility::All) {
    for (std::size_t i = 0; i < shown_->size(); ++i) {
      shown_->points[i] = source_->points[i];
    }
    hiddenPoints_ = 0;
    emit shownChanged();  // the hidden points come back; the filter applies again when annotating resumes
  }
  active_ = false;
  review_.clear();
  reviewIndex_ = -1;
  status_ = tr("Not annotating (earlier labels were autosaved). Tick \"Annotate the shown cloud\" to label it.");
  emit stateChanged();
}

void AnnotationSession::replaceDocument(core::PointLabels labels) {
  clearHighlight();
  document_ = annotation::LabelDocument(std::move(labels));
  ++generation_;
  recolorAll();
}

QString AnnotationSession::setClassTable(core::ClassTable table) {
  if (const auto problem = table.problem()) {
    return QString::fromStdString(*problem);
  }
  if (active_) {
    if (const auto problem = io::labelProblem(document_.labels(), document_.size(), table)) {
      return tr("the labels use a class the new list lacks (%1)").arg(QString::fromStdString(*problem));
    }
  }
  table_ = std::move(table);
  instanceColors_ = instancePalette(table_);
  const core::ClassTable::Entry* apple = table_.find(std::string("apple"));
  if (currentClass_ == 0 || table_.find(currentClass_) == nullptr) {
    currentClass_ = apple != nullptr ? apple->id : 0;
  }
  if (active_) {
    recolorAll();
    emit shownChanged();
  }
  emit classTableChanged();
  updateStatus();
  return {};
}

void AnnotationSession::setCurrentClass(std::uint16_t id) {
  if (table_.find(id) == nullptr || id == currentClass_) {
    return;
  }
  currentClass_ = id;
  if (active_ && visibility_ == Visibility::OnlyCurrentClass) {
    applyVisibility();
  }
  emit stateChanged();
}

void AnnotationSession::setCurrentInstance(std::uint16_t instance) {
  if (instance != currentInstance_) {
    currentInstance_ = instance;
    emit stateChanged();
  }
}

void AnnotationSession::newInstance() {
  setCurrentInstance(document_.newInstanceId());
}

void AnnotationSession::setTool(Tool tool) {
  if (tool != tool_) {
    tool_ = tool;
    updateStatus();
  }
}

void AnnotationSession::setBrushRadius(int pixels) {
  const int clamped = std::clamp(pixels, 1, 200);
  if (clamped != brushRadius_) {
    brushRadius_ = clamped;
    emit stateChanged();
  }
}

void AnnotationSession::setVisibleOnly(bool on) {
  if (on != visibleOnly_) {
    visibleOnly_ = on;
    emit stateChanged();
  }
}

std::vector<core::Rgb8> AnnotationSession::instancePalette(const core::ClassTable& table) {
  std::vector<core::Rgb8> reserved{core::kHighlightColor, core::Rgb8{255, 255, 255}};  // the highlight, the eraser
  for (const auto& e : table.entries) {
    reserved.push_back(e.color);
  }
  return core::paletteAvoiding(reserved);
}

core::Rgb8 AnnotationSession::labelColor(std::uint16_t classId, std::uint16_t instance) const {
  const core::ClassTable::Entry* e = table_.find(classId);
  if (e != nullptr && e->things && instance != 0) {
    return instanceColors_[static_cast<std::size_t>(instance - 1) % instanceColors_.size()];
  }
  return e != nullptr ? e->color : core::Rgb8{255, 0, 255};
}

core::Rgb8 AnnotationSession::colorOf(std::size_t point) const {
  const auto& labels = document_.labels();
  if (labels.classes[point] == 0) {
    return source_->hasColors() ? source_->colors[point] : core::Rgb8{170, 170, 170};
  }
  return labelColor(labels.classes[point], labels.instances[point]);
}

void AnnotationSession::recolorAll() {
  if (!shown_ || shown_->size() != document_.size()) {
    return;
  }
  for (std::size_t i = 0; i < shown_->size(); ++i) {
    shown_->colors[i] = colorOf(i);
  }
}

void AnnotationSession::recolor(const std::vector<std::uint32_t>& points) {
  for (const std::uint32_t i : points) {
    shown_->colors[i] = colorOf(i);
  }
  emit colorsChanged(points);
}

void AnnotationSession::preview(const std::vector<std::uint32_t>& points, bool erase) {
  if (!active_) {
    return;
  }
  const core::Rgb8 color = erase ? core::Rgb8{255, 255, 255} : labelColor(currentClass_, currentInstance_);
  for (const std::uint32_t i : points) {
    if (i < shown_->size()) {
      shown_->colors[i] = color;
    }
  }
  emit colorsChanged(points);
}

annotation::LabelChange AnnotationSession::currentChange(bool erase) const {
  annotation::LabelChange change;
  change.classId = erase ? std::uint16_t{0} : currentClass_;
  const core::ClassTable::Entry* e = table_.find(*change.classId);
  change.instance = erase || e == nullptr || !e->things ? std::uint16_t{0} : currentInstance_;
  return change;
}

QString AnnotationSession::changeDescription(const annotation::LabelChange& change, const QString& what) const {
  if (change.classId && *change.classId == 0) {
    return tr("erase (%1)").arg(what);
  }
  const core::ClassTable::Entry* e = change.classId ? table_.find(*change.classId) : nullptr;
  return tr("%1: %2, instance %3")
      .arg(what, e != nullptr ? QString::fromStdString(e->name) : QString())
      .arg(change.instance.value_or(0));
}

std::size_t AnnotationSession::label(const std::vector<std::uint32_t>& points, bool erase, const QString& what) {
  if (!active_) {
    return 0;
  }
  const annotation::LabelChange change = currentChange(erase);
  return edit(points, change, changeDescription(change, what));
}

std::size_t AnnotationSession::edit(const std::vector<std::uint32_t>& points, const annotation::LabelChange& change,
                                    const QString& description) {
  clearHighlight();
  const std::size_t changed = document_.apply(points, change, description.toStdString());
  labelsEdited(points, changed, description);  // recolouring `points` also restores a stroke's preview
  return changed;
}

void AnnotationSession::labelsEdited(const std::vector<std::uint32_t>& points, std::size_t changed,
                                     const QString& description) {
  recolor(points);
  if (changed > 0) {
    if (!description.isEmpty()) {
      emit logLine(tr("%1 (%n point(s))", nullptr, static_cast<int>(changed)).arg(description));
    }
    emit labelsChanged();
    if (visibility_ != Visibility::All) {
      applyVisibility();  // newly labelled points may hide, unlabelled ones come back
    }
  }
  updateStatus();
}

bool AnnotationSession::undo() {
  return step(true);
}

bool AnnotationSession::redo() {
  return step(false);
}

bool AnnotationSession::step(bool back) {
  if (!active_ || !(back ? document_.canUndo() : document_.canRedo())) {
    return false;
  }
  // The edit knows its points: no need to compare the whole cloud's labels before and after.
  const std::vector<std::uint32_t> points = back ? document_.undoPoints() : document_.redoPoints();
  (void)(back ? document_.undo() : document_.redo());
  clearHighlight();
  labelsEdited(points, points.size(), {});
  return true;
}

void AnnotationSession::setStatus(const QString& text) {
  status_ = text;
  emit stateChanged();
}

void AnnotationSession::updateStatus() {
  if (active_) {
    const auto& classes = document_.labels().classes;
    const auto labelled =
        static_cast<std::size_t>(std::count_if(classes.begin(), classes.end(), [](auto c) { return c != 0; }));
    // Brush, box and lasso are dragged; the fills and the eyedropper are clicks.
    const bool dragged = tool_ == Tool::Brush || tool_ == Tool::Box || tool_ == Tool::Lasso;
    status_ = tr("%1 of %2 points labelled%3. %4: %5; Ctrl erases; Shift goes through.")
                  .arg(labelled)
                  .arg(document_.size())
                  .arg(document_.modified() ? tr(" (unsaved)") : QString())
                  .arg(dragged ? tr("Left drag") : tr("Left click"))
                  .arg(toolName(tool_).toLower());
  }
  emit stateChanged();
}

}  // namespace pomeseg::widgets
