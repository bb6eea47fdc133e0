#include "widgets/annotation/annotation_supervisor.h"

#include "widgets/view/point_cloud_view.h"

#include "engine/annotation/instance_spheres.h"
#include "engine/annotation/run_labels.h"
#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

#include <QAction>
#include <QCheckBox>
#include <QDateTime>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QPixmap>
#include <QScrollArea>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTimer>

#include <algorithm>

namespace pomeseg::widgets {
namespace {

std::vector<std::uint32_t> unite(std::vector<std::uint32_t> a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

AnnotationSupervisor::AnnotationSupervisor(QMainWindow* window, PointCloudView* view, QMenu* editMenu, QMenu* viewMenu)
    : QObject(window), window_(window), view_(view) {
  auto* panel = new QWidget(window);
  panel->setObjectName(QStringLiteral("AnnotationPanel"));
  buildPanel(panel);
  dock_ = new QDockWidget(tr("Annotate"), window);
  dock_->setObjectName(QStringLiteral("AnnotateDock"));
  auto* scroll = new QScrollArea(window);  // the controls scroll, so that the window can be small
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  dock_->setWidget(scroll);
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  // Tabbed with the Cloud dock: the right column keeps its height.
  if (auto* cloudDock = window->findChild<QDockWidget*>(QStringLiteral("CloudDock")); cloudDock != nullptr) {
    window->tabifyDockWidget(cloudDock, dock_);
    cloudDock->raise();
  }
  if (viewMenu != nullptr) {
    viewMenu->addAction(dock_->toggleViewAction());
  }
  undoAction_ = new QAction(tr("&Undo"), this);
  undoAction_->setShortcut(QKeySequence::Undo);
  redoAction_ = new QAction(tr("&Redo"), this);
  redoAction_->setShortcuts({QKeySequence::Redo, QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)});
  connect(undoAction_, &QAction::triggered, this, [this] { (void)undo(); });
  connect(redoAction_, &QAction::triggered, this, [this] { (void)redo(); });
  if (editMenu != nullptr) {
    editMenu->addAction(undoAction_);
    editMenu->addAction(redoAction_);
  }
  window->addAction(undoAction_);
  window->addAction(redoAction_);
  (void)setClassTable(core::ClassTable::standard());
  connect(enabled_, &QCheckBox::toggled, this, [this](bool on) {
    if (on && !active_ && !begin()) {
      enabled_->setChecked(false);
    } else if (!on && active_) {
      end();
    }
  });
  connect(view_, &PointCloudView::stroke, this, &AnnotationSupervisor::onStroke);
  recoveryDirectory_ =
      std::filesystem::path(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString()) / "recovery";
  autosave_ = new QTimer(this);
  autosave_->setInterval(60000);
  connect(autosave_, &QTimer::timeout, this, [this] {
    if (const QString error = autosaveNow(); !error.isEmpty()) {
      emit logLine(tr("Autosave failed: %1").arg(error));
    }
  });
  autosave_->start();
  updateState();
}

void AnnotationSupervisor::setAutosaveInterval(int milliseconds) { autosave_->setInterval(std::max(10, milliseconds)); }
void AnnotationSupervisor::setRecoveryDirectory(std::filesystem::path directory) { recoveryDirectory_ = std::move(directory); }

QString AnnotationSupervisor::autosaveNow() {
  if (!active_ || !document_.modified() || document_.edits() == autosavedEdits_) {
    return {};
  }
  try {
    std::error_code ec;
    std::filesystem::create_directories(recoveryDirectory_, ec);
    io::writeLabelledCloud(recoveryDirectory_ / "labels.pcd", *source_, document_.labels(), io::CloudEncoding::Binary);
    io::writeJsonFile(recoveryDirectory_ / "recovery.json",
                      {{"format", "pomeseg-recovery"},
                       {"points", document_.size()},
                       {"source", window_->windowTitle().toStdString()},
                       {"saved_at", QDateTime::currentDateTime().toString(Qt::ISODate).toStdString()}});
    autosavedEdits_ = document_.edits();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSupervisor::recoveryDescription() const {
  const std::filesystem::path labels = recoveryDirectory_ / "labels.pcd";
  std::error_code ec;
  if (!std::filesystem::exists(labels, ec)) {
    return {};
  }
  try {
    const nlohmann::json j = io::readJsonFile(recoveryDirectory_ / "recovery.json");
    const std::string source = j.value("source", std::string());
    return tr("Unsaved labels of %1 points%2, autosaved %3")
        .arg(j.value("points", 0))
        .arg(source.empty() ? QString() : tr(" (%1)").arg(QString::fromStdString(source)))
        .arg(QString::fromStdString(j.value("saved_at", std::string())));
  } catch (const core::InputError&) {
    return tr("Unsaved labels (no description)");
  }
}

QString AnnotationSupervisor::recover() {
  try {
    io::LabelledCloud recovered = io::readLabelledCloud(recoveryDirectory_ / "labels.pcd", table_);
    auto cloud = std::make_shared<const core::PointCloud>(std::move(recovered.cloud));
    end();
    view_->setCloud(cloud);
    if (!begin(std::move(recovered.labels))) {
      return tr("the recovered cloud is empty");
    }
    emit logLine(tr("Recovered unsaved labels (%n point(s)); save them to keep them", nullptr,
                    static_cast<int>(document_.size())));
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

void AnnotationSupervisor::discardRecovery() {
  std::error_code ec;
  std::filesystem::remove(recoveryDirectory_ / "labels.pcd", ec);
  std::filesystem::remove(recoveryDirectory_ / "recovery.json", ec);
  autosavedEdits_ = static_cast<std::size_t>(-1);
}

QString AnnotationSupervisor::setClassTable(core::ClassTable table) {
  if (const auto problem = table.problem()) {
    return QString::fromStdString(*problem);
  }
  if (active_) {
    if (const auto problem = io::labelProblem(document_.labels(), document_.size(), table)) {
      return tr("the labels use a class the new list lacks (%1)").arg(QString::fromStdString(*problem));
    }
  }
  const std::uint16_t keep = class_->count() > 0 ? currentClass() : 0;
  table_ = std::move(table);
  class_->clear();
  for (const auto& e : table_.entries) {
    QPixmap swatch(12, 12);
    swatch.fill(QColor(e.color.r, e.color.g, e.color.b));
    class_->addItem(QIcon(swatch), QStringLiteral("%1  %2").arg(e.id).arg(QString::fromStdString(e.name)), e.id);
  }
  const core::ClassTable::Entry* apple = table_.find(std::string("apple"));
  setCurrentClass(keep != 0 && table_.find(keep) != nullptr ? keep : apple != nullptr ? apple->id : 0);
  if (active_) {
    recolorAll();
    view_->updateCloud(shown_);
  }
  return {};
}

void AnnotationSupervisor::setCurrentClass(std::uint16_t id) {
  const int index = class_->findData(id);
  if (index >= 0) {
    class_->setCurrentIndex(index);
  }
}

void AnnotationSupervisor::setCurrentInstance(std::uint16_t instance) { instance_->setValue(instance); }
std::uint16_t AnnotationSupervisor::currentClass() const { return static_cast<std::uint16_t>(class_->currentData().toUInt()); }
std::uint16_t AnnotationSupervisor::currentInstance() const { return static_cast<std::uint16_t>(instance_->value()); }
void AnnotationSupervisor::setTool(Tool tool) { tool_->setCurrentIndex(static_cast<int>(tool)); }
void AnnotationSupervisor::setBrushRadius(int pixels) { radius_->setValue(pixels); }
void AnnotationSupervisor::setVisibleOnly(bool on) { visibleOnly_->setChecked(on); }

bool AnnotationSupervisor::begin(std::optional<core::PointLabels> labels) {
  const auto cloud = view_->cloud();
  if (!cloud || cloud->empty()) {
    status_->setText(tr("Nothing to annotate: open a cloud or run a scan first."));
    return false;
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
    document_ = annotation::LabelDocument(labels && labels->size() == cloud->size()
                                              ? *labels
                                              : core::PointLabels::unlabelled(cloud->size()));
    autosavedEdits_ = static_cast<std::size_t>(-1);
  }
  active_ = true;
  if (!resume) {
    recolorAll();
  }
  view_->setColorMode(ColorMode::Rgb);
  if (visibility() != Visibility::All) {
    applyVisibility();  // also shows shown_
  } else if (!resume) {
    view_->updateCloud(shown_);
  }
  view_->setStrokeMode(true);
  enabled_->setChecked(true);
  emit logLine((resume ? tr("Annotating again (%n point(s))", nullptr, static_cast<int>(cloud->size()))
                       : tr("Annotating %n point(s)", nullptr, static_cast<int>(cloud->size()))));
  rebuildReview();
  updateState();
  return true;
}

void AnnotationSupervisor::end() {
  if (!active_) {
    return;
  }
  if (const QString error = autosaveNow(); !error.isEmpty()) {
    emit logLine(tr("Autosave failed: %1").arg(error));
  }
  clearHighlight();
  if (visibility() != Visibility::All) {
    for (std::size_t i = 0; i < shown_->size(); ++i) {
      shown_->points[i] = source_->points[i];
    }
    view_->updateCloud(shown_);  // the hidden points come back; the filter applies again when annotating resumes
  }
  active_ = false;
  view_->setStrokeMode(false);
  enabled_->setChecked(false);
  updateState();
  updateReviewState();
}

core::Rgb8 AnnotationSupervisor::labelColor(std::uint16_t classId, std::uint16_t instance) const {
  const core::ClassTable::Entry* e = table_.find(classId);
  if (e != nullptr && e->things && instance != 0) {
    return core::categoricalColor(static_cast<int>(instance) - 1);
  }
  return e != nullptr ? e->color : core::Rgb8{255, 0, 255};
}

core::Rgb8 AnnotationSupervisor::colorOf(std::size_t point) const {
  const auto& labels = document_.labels();
  if (labels.classes[point] == 0) {
    return source_->hasColors() ? source_->colors[point] : core::Rgb8{170, 170, 170};
  }
  return labelColor(labels.classes[point], labels.instances[point]);
}

void AnnotationSupervisor::recolorAll() {
  for (std::size_t i = 0; i < shown_->size(); ++i) {
    shown_->colors[i] = colorOf(i);
  }
}

void AnnotationSupervisor::recolor(const std::vector<std::uint32_t>& points) {
  for (const std::uint32_t i : points) {
    shown_->colors[i] = colorOf(i);
  }
  view_->refreshColors(points);
}

void AnnotationSupervisor::onStroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers) {
  if (!active_) {
    return;
  }
  QElapsedTimer timer;
  timer.start();
  const Eigen::Vector2f p(static_cast<float>(position.x()), static_cast<float>(position.y()));
  const auto tool = static_cast<Tool>(tool_->currentIndex());
  if (tool == Tool::SupervoxelFill || tool == Tool::RegionFill || tool == Tool::Pick) {
    if (phase == 2) {  // a click: on release
      if (tool == Tool::Pick) {
        (void)pickAt(position);
      } else {
        (void)fillAt(position, modifiers);
      }
    }
    lastStrokeMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    return;
  }
  if (phase == 0) {
    projection_ = view_->screenProjection();
    depth_ = visibleOnly_->isChecked() && !(modifiers & Qt::ShiftModifier) ? view_->depthImage() : annotation::DepthImage{};
    stroke_ = {};
    stroke_.kind = tool == Tool::Brush ? annotation::SelectionShape::Kind::Brush
                   : tool == Tool::Box ? annotation::SelectionShape::Kind::Box
                                       : annotation::SelectionShape::Kind::Lasso;
    stroke_.radius = static_cast<float>(radius_->value() * view_->devicePixelRatioF());
    stroke_.path = {p};
    strokePoints_.clear();
  } else if (tool == Tool::Box) {
    stroke_.path.resize(1);
    stroke_.path.push_back(p);
  } else {
    stroke_.path.push_back(p);
  }
  if (tool == Tool::Brush) {
    // Paint as the cursor moves: select under the newest segment and show it at once.
    annotation::SelectionShape segment = stroke_;
    segment.path.assign(stroke_.path.end() - std::min<std::ptrdiff_t>(2, static_cast<std::ptrdiff_t>(stroke_.path.size())),
                        stroke_.path.end());
    annotation::SelectionOptions options;
    options.visibleOnly = !depth_.empty();
    const auto selected = annotation::selectOnScreen(*shown_, projection_, segment, options, &depth_);
    strokePoints_ = unite(std::move(strokePoints_), selected);
    const bool erase = (modifiers & Qt::ControlModifier) != 0;
    const core::Rgb8 preview = erase ? core::Rgb8{255, 255, 255} : labelColor(currentClass(), currentInstance());
    for (const std::uint32_t i : selected) {
      shown_->colors[i] = preview;
    }
    view_->refreshColors(selected);
  }
  if (phase == 2) {
    if (tool == Tool::Brush) {
      applySelection(modifiers, tr("brush"));
    } else {
      annotation::SelectionOptions options;
      options.visibleOnly = !depth_.empty();
      strokePoints_ = annotation::selectOnScreen(*shown_, projection_, stroke_, options, &depth_);
      applySelection(modifiers, tool == Tool::Box ? tr("box") : tr("lasso"));
    }
  }
  lastStrokeMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
}

annotation::LabelChange AnnotationSupervisor::currentChange(bool erase) const {
  annotation::LabelChange change;
  change.classId = erase ? std::uint16_t{0} : currentClass();
  const core::ClassTable::Entry* e = table_.find(*change.classId);
  change.instance = erase || e == nullptr || !e->things ? std::uint16_t{0} : currentInstance();
  return change;
}

QString AnnotationSupervisor::changeDescription(const annotation::LabelChange& change, const QString& what) const {
  if (change.classId && *change.classId == 0) {
    return tr("erase (%1)").arg(what);
  }
  const core::ClassTable::Entry* e = change.classId ? table_.find(*change.classId) : nullptr;
  return tr("%1: %2, instance %3")
      .arg(what, e != nullptr ? QString::fromStdString(e->name) : QString())
      .arg(change.instance.value_or(0));
}

std::size_t AnnotationSupervisor::edit(const std::vector<std::uint32_t>& points, const annotation::LabelChange& change,
                                       const QString& description) {
  clearHighlight();
  const std::size_t changed = document_.apply(points, change, description.toStdString());
  labelsEdited(points, changed, description);  // recolouring `points` also restores a stroke's preview
  return changed;
}

void AnnotationSupervisor::labelsEdited(const std::vector<std::uint32_t>& points, std::size_t changed,
                                        const QString& description) {
  recolor(points);
  if (changed > 0) {
    if (!description.isEmpty()) {
      emit logLine(tr("%1 (%n point(s))", nullptr, static_cast<int>(changed)).arg(description));
    }
    emit labelsChanged();
    if (visibility() != Visibility::All) {
      applyVisibility();  // newly labelled points may hide, unlabelled ones come back
    }
  }
  updateState();
}

void AnnotationSupervisor::applySelection(Qt::KeyboardModifiers modifiers, const QString& what) {
  const annotation::LabelChange change = currentChange((modifiers & Qt::ControlModifier) != 0);
  (void)edit(strokePoints_, change, changeDescription(change, what));
  strokePoints_.clear();
}

void AnnotationSupervisor::savedTo(const std::filesystem::path& path, const QString& what) {
  document_.markSaved();
  discardRecovery();  // the work is safe: no recovery offer next time
  emit logLine(tr("%1 saved to %2").arg(what, QString::fromStdString(path.string())));
  updateState();
}

bool AnnotationSupervisor::undo() {
  return step(true);
}

bool AnnotationSupervisor::redo() {
  return step(false);
}

bool AnnotationSupervisor::step(bool back) {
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

QString AnnotationSupervisor::save(const std::filesystem::path& path) {
  if (!active_) {
    return tr("nothing is being annotated");
  }
  try {
    const std::string ext = path.extension().string();
    if (ext == ".label") {
      io::writeSemanticKittiLabels(path, document_.labels());
      io::writeKittiBin(std::filesystem::path(path).replace_extension(".bin"), *source_);
    } else if (ext == ".json") {
      io::writeJsonFile(path, annotation::applesJsonFromSpheres(
                                  annotation::fitInstanceSpheres(*source_, document_.labels(), table_), table_));
    } else {
      io::writeLabelledCloud(path, *source_, document_.labels());
    }
    savedTo(path, tr("Labels"));
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSupervisor::importLabels(const std::filesystem::path& path) {
  if (!active_ && !begin()) {
    return tr("nothing to label: open a cloud first");
  }
  try {
    core::PointLabels labels;
    if (std::filesystem::is_directory(path)) {
      // A run folder: its point estimate becomes suggestions to review and accept.
      annotation::RunLabels run = annotation::pointEstimateLabels(path, table_);
      if (run.labels.size() != source_->size()) {
        return tr("%1: the run's map has %2 points, the shown cloud %3")
            .arg(QString::fromStdString(path.string()))
            .arg(run.labels.size())
            .arg(source_->size());
      }
      return setSuggestions(std::move(run.labels), std::move(run.pointPart),
                            tr("run %1").arg(QString::fromStdString(path.filename().string())));
    }
    if (path.extension() == ".label") {
      labels = io::readSemanticKittiLabels(path, source_->size(), table_);
    } else {
      io::LabelledCloud labelled = io::readLabelledCloud(path, table_);
      labels = std::move(labelled.labels);
    }
    if (const auto problem = io::labelProblem(labels, source_->size(), table_)) {
      return QString::fromStdString(path.string() + ": " + *problem);
    }
    labels.entropy.clear();
    clearHighlight();
    document_ = annotation::LabelDocument(std::move(labels));
    autosavedEdits_ = static_cast<std::size_t>(-1);
    recolorAll();
    if (visibility() != Visibility::All) {
      applyVisibility();  // the filter follows the imported labels
    } else {
      view_->updateCloud(shown_);
    }
    emit logLine(tr("Labels loaded from %1").arg(QString::fromStdString(path.string())));
    emit labelsChanged();
    updateState();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

void AnnotationSupervisor::updateState() {
  undoAction_->setEnabled(active_ && document_.canUndo());
  redoAction_->setEnabled(active_ && document_.canRedo());
  undoAction_->setText(document_.canUndo() ? tr("&Undo %1").arg(QString::fromStdString(document_.undoText())) : tr("&Undo"));
  redoAction_->setText(document_.canRedo() ? tr("&Redo %1").arg(QString::fromStdString(document_.redoText())) : tr("&Redo"));
  if (active_) {
    std::size_t labelled = 0;
    for (const auto c : document_.labels().classes) {
      labelled += c != 0 ? 1 : 0;
    }
    status_->setText(tr("%1 of %2 points labelled%3. Left drag: %4; Ctrl erases; Shift goes through.")
                         .arg(labelled)
                         .arg(document_.size())
                         .arg(document_.modified() ? tr(" (unsaved)") : QString())
                         .arg(tool_->currentText().toLower()));
  }
}

}  // namespace pomeseg::widgets
