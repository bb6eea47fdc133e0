#include "widgets/annotation_supervisor.h"

#include "widgets/point_cloud_view.h"
#include "widgets/scan_session.h"

#include "engine/annotation/instance_spheres.h"
#include "engine/annotation/run_labels.h"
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
#include <QFormLayout>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QPixmap>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTimer>
#include <QVBoxLayout>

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
  auto* layout = new QVBoxLayout(panel);
  enabled_ = new QCheckBox(tr("Annotate the shown cloud"), panel);
  enabled_->setToolTip(tr("The left button labels points; middle / right buttons and the wheel move the camera"));
  layout->addWidget(enabled_);
  auto* form = new QFormLayout;
  class_ = new QComboBox(panel);
  instance_ = new QSpinBox(panel);
  instance_->setRange(0, 65535);
  instance_->setToolTip(tr("0 = no instance (leaves, branches, …)"));
  newInstance_ = new QPushButton(tr("New instance"), panel);
  newInstance_->setToolTip(tr("The next free instance id (N)"));
  newInstance_->setShortcut(QKeySequence(Qt::Key_N));
  tool_ = new QComboBox(panel);
  tool_->addItems({tr("Brush"), tr("Box"), tr("Lasso")});
  radius_ = new QSpinBox(panel);
  radius_->setRange(1, 200);
  radius_->setValue(20);
  radius_->setSuffix(tr(" px"));
  visibleOnly_ = new QCheckBox(tr("Only visible points (Shift: through)"), panel);
  visibleOnly_->setChecked(true);
  form->addRow(tr("Class"), class_);
  form->addRow(tr("Instance"), instance_);
  form->addRow(QString(), newInstance_);
  form->addRow(tr("Tool"), tool_);
  form->addRow(tr("Brush radius"), radius_);
  layout->addLayout(form);
  layout->addWidget(visibleOnly_);
  status_ = new QLabel(tr("Open a cloud or scan, then tick Annotate."), panel);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);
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
  setClassTable(core::ClassTable::standard());
  connect(enabled_, &QCheckBox::toggled, this, [this](bool on) {
    if (on && !active_ && !begin()) {
      enabled_->setChecked(false);
    } else if (!on && active_) {
      end();
    }
  });
  connect(newInstance_, &QPushButton::clicked, this, [this] { instance_->setValue(document_.newInstanceId()); });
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

void AnnotationSupervisor::setClassTable(core::ClassTable table) {
  table_ = std::move(table);
  class_->clear();
  for (const auto& e : table_.entries) {
    QPixmap swatch(12, 12);
    swatch.fill(QColor(e.color.r, e.color.g, e.color.b));
    class_->addItem(QIcon(swatch), QStringLiteral("%1  %2").arg(e.id).arg(QString::fromStdString(e.name)), e.id);
  }
  setCurrentClass(table_.find(std::string("apple")) != nullptr ? table_.find(std::string("apple"))->id : 0);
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
  source_ = cloud;
  shown_ = std::make_shared<core::PointCloud>(*cloud);
  if (!shown_->hasColors()) {
    shown_->colors.assign(shown_->size(), core::Rgb8{170, 170, 170});
  }
  document_ = annotation::LabelDocument(labels && labels->size() == cloud->size()
                                            ? *labels
                                            : core::PointLabels::unlabelled(cloud->size()));
  active_ = true;
  autosavedEdits_ = static_cast<std::size_t>(-1);
  recolorAll();
  view_->setColorMode(ColorMode::Rgb);
  view_->updateCloud(shown_);
  view_->setStrokeMode(true);
  enabled_->setChecked(true);
  emit logLine(tr("Annotating %n point(s)", nullptr, static_cast<int>(cloud->size())));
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
  active_ = false;
  view_->setStrokeMode(false);
  enabled_->setChecked(false);
  updateState();
}

core::Rgb8 AnnotationSupervisor::colorOf(std::size_t point) const {
  const auto& labels = document_.labels();
  const std::uint16_t cls = labels.classes[point];
  if (cls == 0) {
    return source_->hasColors() ? source_->colors[point] : core::Rgb8{170, 170, 170};
  }
  const core::ClassTable::Entry* e = table_.find(cls);
  if (e != nullptr && e->things && labels.instances[point] != 0) {
    return objectColor(static_cast<int>(labels.instances[point]) - 1);
  }
  return e != nullptr ? e->color : core::Rgb8{255, 0, 255};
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
    const core::ClassTable::Entry* e = table_.find(currentClass());
    const core::Rgb8 preview = erase ? core::Rgb8{255, 255, 255}
                               : e != nullptr && e->things && currentInstance() != 0
                                   ? objectColor(static_cast<int>(currentInstance()) - 1)
                                   : (e != nullptr ? e->color : core::Rgb8{255, 0, 255});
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

void AnnotationSupervisor::applySelection(Qt::KeyboardModifiers modifiers, const QString& what) {
  const bool erase = (modifiers & Qt::ControlModifier) != 0;
  annotation::LabelChange change;
  change.classId = erase ? std::uint16_t{0} : currentClass();
  const core::ClassTable::Entry* e = table_.find(*change.classId);
  change.instance = erase || e == nullptr || !e->things ? std::uint16_t{0} : currentInstance();
  const QString description = erase ? tr("erase (%1)").arg(what)
                                    : tr("%1: %2, instance %3")
                                          .arg(what, e != nullptr ? QString::fromStdString(e->name) : QString())
                                          .arg(*change.instance);
  const std::size_t changed = document_.apply(strokePoints_, change, description.toStdString());
  recolor(strokePoints_);  // also restores the preview of points that did not change
  if (changed > 0) {
    emit logLine(tr("%1 (%n point(s))", nullptr, static_cast<int>(changed)).arg(description));
    emit labelsChanged();
  }
  strokePoints_.clear();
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
  const core::PointLabels before = document_.labels();
  (void)(back ? document_.undo() : document_.redo());
  std::vector<std::uint32_t> changed;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before.classes[i] != document_.labels().classes[i] || before.instances[i] != document_.labels().instances[i]) {
      changed.push_back(static_cast<std::uint32_t>(i));
    }
  }
  recolor(changed);
  emit labelsChanged();
  updateState();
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
    document_.markSaved();
    discardRecovery();
    emit logLine(tr("Labels saved to %1").arg(QString::fromStdString(path.string())));
    updateState();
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
      labels = annotation::pointEstimateLabels(path, table_).labels;
    } else if (path.extension() == ".label") {
      labels = io::readSemanticKittiLabels(path, source_->size(), table_);
    } else {
      io::LabelledCloud labelled = io::readLabelledCloud(path, table_);
      labels = std::move(labelled.labels);
    }
    if (const auto problem = io::labelProblem(labels, source_->size(), table_)) {
      return QString::fromStdString(path.string() + ": " + *problem);
    }
    labels.entropy.clear();
    document_ = annotation::LabelDocument(std::move(labels));
    autosavedEdits_ = static_cast<std::size_t>(-1);
    recolorAll();
    view_->updateCloud(shown_);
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
