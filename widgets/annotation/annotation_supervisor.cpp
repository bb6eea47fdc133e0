#include "widgets/annotation/annotation_supervisor.h"

#include "engine/core/error.h"
#include "widgets/annotation/class_table_dialog.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/view/wheel_guard.h"

#include <QAction>
#include <QApplication>
#include <QDateTime>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QScrollArea>
#include <QStandardPaths>
#include <QTimer>

#include <algorithm>
#include <array>

namespace pomeseg::widgets {
namespace {

/// How far from the cursor (logical pixels) a click finds its point.
constexpr float kClickRadius = 8.0F;

std::vector<std::uint32_t> unite(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

/// A window-wide action (works whichever dock has focus, also when the Annotate tab is hidden).
QAction* windowAction(QMainWindow* window, QMenu* menu, const QString& text, const QKeySequence& key) {
  auto* action = new QAction(text, window);
  action->setShortcut(key);
  window->addAction(action);
  menu->addAction(action);
  return action;
}

}  // namespace

AnnotationSupervisor::AnnotationSupervisor(QMainWindow* window, PointCloudView* view, QMenu* editMenu, QMenu* viewMenu)
    : QObject(window), window_(window), view_(view), session_(new AnnotationSession(this)) {
  auto* labelMenu = new QMenu(tr("&Label"), window_);
  const QList<QAction*> menus = window_->menuBar()->actions();
  window_->menuBar()->insertMenu(menus.isEmpty() ? nullptr : menus.back(), labelMenu);  // before Help
  panel_ = new AnnotationPanel(session_, createActions(labelMenu), window);
  dock_ = new QDockWidget(tr("Annotate"), window);
  dock_->setObjectName(QStringLiteral("AnnotateDock"));
  auto* scroll = new QScrollArea(window);  // the controls scroll, so that the window can be small
  scroll->setWidget(panel_);
  guardWheel(panel_);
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
  connect(undoAction_, &QAction::triggered, session_, [this] { (void)session_->undo(); });
  connect(redoAction_, &QAction::triggered, session_, [this] { (void)session_->redo(); });
  if (editMenu != nullptr) {
    editMenu->addAction(undoAction_);
    editMenu->addAction(redoAction_);
  }
  window->addAction(undoAction_);
  window->addAction(redoAction_);

  connect(panel_, &AnnotationPanel::annotateToggled, this, [this](bool on) {
    if (on && !session_->active()) {
      (void)begin();  // a problem shows in the panel's status line
    } else if (!on && session_->active()) {
      end();
    }
  });
  connect(panel_, &AnnotationPanel::editClassesRequested, this, &AnnotationSupervisor::editClasses);
  trainer_ = new ColorModelTrainer(this);
  colorModels_ =
      std::filesystem::path(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString()) /
      "colour-models";
  connect(panel_, &AnnotationPanel::trainColorModelRequested, this, [this] {
    if (const QString problem = trainColorModel(); !problem.isEmpty()) {
      session_->setStatus(problem);
    }
  });
  connect(trainer_, &ColorModelTrainer::progress, this, [this](double fraction, const QString& message) {
    session_->setStatus(tr("Training the colour model: %1% %2").arg(qRound(fraction * 100.0)).arg(message));
  });
  connect(trainer_, &ColorModelTrainer::finished, this, [this](const ColorModelTraining& r) {
    if (!r.error.isEmpty()) {
      session_->setStatus(tr("Colour model not trained: %1").arg(r.error));
      emit logLine(tr("Colour model not trained: %1").arg(r.error));
      return;
    }
    const QString file = QString::fromStdString(r.model.string());
    const QString summary =
        tr("Colour model trained in %1 s from %2 apple and %3 other labelled points: it keeps %4% of the apple "
           "points and %5% of the others (on its own labels). Saved as %6; the scan pipeline's colour filter uses "
           "it from the next scan, and the suggestions show what it keeps.")
            .arg(r.seconds, 0, 'f', 1)
            .arg(r.fruitPoints)
            .arg(r.otherPoints)
            .arg(r.fruitKept * 100.0, 0, 'f', 0)
            .arg(r.otherKept * 100.0, 0, 'f', 0)
            .arg(file);
    if (session_->active()) {
      if (const QString e = session_->setSuggestions(r.suggestions, {}, tr("colour model %1").arg(file));
          !e.isEmpty()) {
        emit logLine(tr("No suggestions from the colour model: %1").arg(e));
      }
    }
    session_->setStatus(summary);
    emit logLine(summary);
    emit colorModelTrained(file);
  });
  connect(view_, &PointCloudView::stroke, this, &AnnotationSupervisor::onStroke);
  connect(session_, &AnnotationSession::shownChanged, this, [this] { view_->updateCloud(session_->shown()); });
  connect(session_, &AnnotationSession::colorsChanged, view_, &PointCloudView::refreshColors);
  connect(session_, &AnnotationSession::reviewItemShown, this, &AnnotationSupervisor::frame);
  connect(session_, &AnnotationSession::stateChanged, this, &AnnotationSupervisor::updateUndoActions);
  connect(session_, &AnnotationSession::logLine, this, &AnnotationSupervisor::logLine);
  connect(session_, &AnnotationSession::labelsChanged, this, &AnnotationSupervisor::labelsChanged);
  connect(session_, &AnnotationSession::fillFinished, this, [this] {
    if (busyCursor_) {
      QApplication::restoreOverrideCursor();
      busyCursor_ = false;
    }
  });

  autosave_ = new QTimer(this);
  autosave_->setInterval(60000);
  connect(autosave_, &QTimer::timeout, this, [this] {
    if (const QString error = autosaveNow(); !error.isEmpty()) {
      emit logLine(tr("Autosave failed: %1").arg(error));
    }
  });
  autosave_->start();
  updateUndoActions();
}

AnnotationActions AnnotationSupervisor::createActions(QMenu* menu) {
  AnnotationActions a;
  a.newInstance = windowAction(window_, menu, tr("&New Instance"), QKeySequence(Qt::Key_N));
  connect(a.newInstance, &QAction::triggered, session_, &AnnotationSession::newInstance);
  menu->addSeparator();
  const std::array<std::pair<Tool, int>, 6> toolKeys{{{Tool::Brush, Qt::Key_B},
                                                      {Tool::Box, Qt::Key_X},
                                                      {Tool::Lasso, Qt::Key_L},
                                                      {Tool::SupervoxelFill, Qt::Key_F},
                                                      {Tool::RegionFill, Qt::Key_G},
                                                      {Tool::Pick, Qt::Key_I}}};
  for (const auto& [tool, key] : toolKeys) {
    QAction* action = windowAction(window_, menu, toolName(tool), QKeySequence(key));
    connect(action, &QAction::triggered, session_, [this, tool = tool] { session_->setTool(tool); });
    a.tools.emplace_back(tool, action);
  }
  menu->addSeparator();
  a.hideLabelled = windowAction(window_, menu, tr("&Hide Labelled Points"), QKeySequence(Qt::Key_H));
  connect(a.hideLabelled, &QAction::triggered, session_, [this] {
    session_->setVisibility(session_->visibility() == Visibility::HideLabelled ? Visibility::All
                                                                               : Visibility::HideLabelled);
  });
  a.onlyCurrentClass =
      windowAction(window_, menu, tr("Show Only the &Current Class"), QKeySequence(Qt::SHIFT | Qt::Key_H));
  connect(a.onlyCurrentClass, &QAction::triggered, session_, [this] {
    session_->setVisibility(session_->visibility() == Visibility::OnlyCurrentClass ? Visibility::All
                                                                                   : Visibility::OnlyCurrentClass);
  });
  menu->addSeparator();
  a.reviewNext = windowAction(window_, menu, tr("Review &Next"), QKeySequence(Qt::Key_BracketRight));
  a.reviewPrevious = windowAction(window_, menu, tr("Review &Previous"), QKeySequence(Qt::Key_BracketLeft));
  a.accept = windowAction(window_, menu, tr("&Accept Item"), QKeySequence(Qt::Key_Y));
  a.acceptAll = windowAction(window_, menu, tr("Accept All &Objects"), QKeySequence(Qt::SHIFT | Qt::Key_Y));
  connect(a.reviewNext, &QAction::triggered, session_, [this] { (void)session_->reviewNext(); });
  connect(a.reviewPrevious, &QAction::triggered, session_, [this] { (void)session_->reviewPrevious(); });
  connect(a.accept, &QAction::triggered, session_, [this] { (void)session_->acceptReviewItem(); });
  connect(a.acceptAll, &QAction::triggered, session_, [this] { (void)session_->acceptAllObjects(); });
  return a;
}

QString AnnotationSupervisor::begin(std::optional<core::PointLabels> labels) {
  if (QString problem = session_->begin(view_->cloud(), std::move(labels)); !problem.isEmpty()) {
    return problem;
  }
  view_->setColorMode(ColorMode::Rgb);
  view_->setStrokeMode(true);
  return {};
}

void AnnotationSupervisor::end() {
  if (!session_->active()) {
    return;
  }
  if (const QString error = autosaveNow(); !error.isEmpty()) {
    emit logLine(tr("Autosave failed: %1").arg(error));
  }
  session_->end();
  view_->setStrokeMode(false);
}

void AnnotationSupervisor::updateUndoActions() {
  const annotation::LabelDocument& document = session_->document();
  const bool active = session_->active();
  undoAction_->setEnabled(active && document.canUndo());
  redoAction_->setEnabled(active && document.canRedo());
  undoAction_->setText(document.canUndo() ? tr("&Undo %1").arg(QString::fromStdString(document.undoText()))
                                          : tr("&Undo"));
  redoAction_->setText(document.canRedo() ? tr("&Redo %1").arg(QString::fromStdString(document.redoText()))
                                          : tr("&Redo"));
}

void AnnotationSupervisor::onStroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers) {
  if (!session_->active()) {
    return;
  }
  QElapsedTimer timer;
  timer.start();
  const Eigen::Vector2f p(static_cast<float>(position.x()), static_cast<float>(position.y()));
  const Tool tool = session_->tool();
  const bool erase = (modifiers & Qt::ControlModifier) != 0;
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
    depth_ =
        session_->visibleOnly() && !(modifiers & Qt::ShiftModifier) ? view_->depthImage() : annotation::DepthImage{};
    stroke_ = {};
    stroke_.kind = tool == Tool::Brush ? annotation::SelectionShape::Kind::Brush
                   : tool == Tool::Box ? annotation::SelectionShape::Kind::Box
                                       : annotation::SelectionShape::Kind::Lasso;
    stroke_.radius = static_cast<float>(session_->brushRadius() * view_->devicePixelRatioF());
    stroke_.path = {p};
    strokePoints_.clear();
  } else if (tool == Tool::Box) {
    stroke_.path.resize(1);
    stroke_.path.push_back(p);
  } else {
    stroke_.path.push_back(p);
  }
  annotation::SelectionOptions options;
  options.visibleOnly = !depth_.empty();
  const core::PointCloud& shown = *session_->shown();
  if (tool == Tool::Brush) {
    // Paint as the cursor moves: select under the newest segment and show it at once.
    annotation::SelectionShape segment = stroke_;
    segment.path.assign(
        stroke_.path.end() - std::min<std::ptrdiff_t>(2, static_cast<std::ptrdiff_t>(stroke_.path.size())),
        stroke_.path.end());
    const auto selected = annotation::selectOnScreen(shown, projection_, segment, options, &depth_);
    strokePoints_ = unite(strokePoints_, selected);
    session_->preview(selected, erase);
  }
  view_->setStrokeOutline(phase == 2 ? std::nullopt : std::optional(stroke_));  // the tool, drawn while dragging
  if (phase == 2) {
    if (tool != Tool::Brush) {
      strokePoints_ = annotation::selectOnScreen(shown, projection_, stroke_, options, &depth_);
    }
    (void)session_->label(strokePoints_, erase, toolName(tool).toLower());
    strokePoints_.clear();
  }
  lastStrokeMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
}

AnnotationSupervisor::~AnnotationSupervisor() {
  if (busyCursor_) {
    QApplication::restoreOverrideCursor();  // a background fill was still running
  }
}

std::optional<std::uint32_t> AnnotationSupervisor::pointUnderCursor(QPointF position, bool visibleOnly) {
  annotation::SelectionOptions options;
  options.visibleOnly = visibleOnly;
  const annotation::DepthImage depth = visibleOnly ? view_->depthImage() : annotation::DepthImage{};
  const auto point =
      annotation::pointAtScreen(*session_->shown(), view_->screenProjection(),
                                {static_cast<float>(position.x()), static_cast<float>(position.y())},
                                kClickRadius * static_cast<float>(view_->devicePixelRatioF()), options, &depth);
  if (!point) {
    session_->setStatus(tr("No point under the cursor."));
  }
  return point;
}

std::size_t AnnotationSupervisor::fillAt(QPointF position, Qt::KeyboardModifiers modifiers) {
  if (!session_->active()) {
    return 0;
  }
  const bool region = session_->tool() == Tool::RegionFill;
  const auto seed = pointUnderCursor(position, session_->visibleOnly() && !(modifiers & Qt::ShiftModifier));
  if (!seed) {
    return 0;
  }
  // Supervoxels of the whole cloud are computed once, here: the wait cursor says the click was taken. A region fill on
  // a big cloud floods on a worker (the view keeps turning); the busy cursor shows until it is applied.
  const bool computesParts = !region && !session_->partsKnown();
  if (computesParts) {
    QApplication::setOverrideCursor(Qt::WaitCursor);
  }
  const std::size_t changed = session_->fill(*seed, region, (modifiers & Qt::ControlModifier) != 0);
  if (computesParts) {
    QApplication::restoreOverrideCursor();
  }
  if (session_->fillRunning() && !busyCursor_) {
    QApplication::setOverrideCursor(Qt::BusyCursor);
    busyCursor_ = true;
  }
  return changed;
}

bool AnnotationSupervisor::pickAt(QPointF position) {
  if (!session_->active()) {
    return false;
  }
  const auto seed = pointUnderCursor(position, session_->visibleOnly());
  return seed && session_->pick(*seed);
}

void AnnotationSupervisor::frame(const Eigen::Vector3f& centroid, float extent) {
  // From the current viewing direction, the item about a third of the view.
  CameraPose pose = view_->cameraPose();
  Eigen::Vector3d direction = pose.position - pose.focalPoint;
  direction = direction.norm() > 1e-9 ? direction.normalized() : Eigen::Vector3d(-1.0, 0.0, 0.3).normalized();
  pose.focalPoint = centroid.cast<double>();
  pose.position = pose.focalPoint + direction * std::max(0.3, 10.0 * static_cast<double>(extent));
  view_->setCameraPose(pose);
}

void AnnotationSupervisor::editClasses() {
  ClassTableDialog dialog(session_->classes(), session_->active() ? &session_->document().labels() : nullptr, window_);
  if (dialog.exec() == QDialog::Accepted) {
    if (const QString error = session_->setClassTable(dialog.table()); !error.isEmpty()) {
      emit logLine(tr("Class list not changed: %1").arg(error));
    } else {
      emit logLine(tr("Class list: %n class(es)", nullptr, static_cast<int>(session_->classes().entries.size())));
    }
  }
}

QString AnnotationSupervisor::save(const std::filesystem::path& path) {
  const QString error = session_->save(path);
  if (error.isEmpty()) {
    recovery_.discard();  // the work is safe: no recovery offer next time
  }
  return error;
}

QString AnnotationSupervisor::saveProject(const std::filesystem::path& path) {
  const QString error = session_->saveProject(path, window_->windowTitle());
  if (error.isEmpty()) {
    recovery_.discard();
  }
  return error;
}

QString AnnotationSupervisor::openProject(const std::filesystem::path& path) {
  const QString error = session_->openProject(path);
  if (error.isEmpty()) {
    view_->setCloud(session_->shown());  // the project's cloud, framed afresh
    view_->setColorMode(ColorMode::Rgb);
    view_->setStrokeMode(true);
  }
  return error;
}

QString AnnotationSupervisor::importSuggestions(const std::filesystem::path& path) {
  if (!session_->active() && !begin().isEmpty()) {
    return tr("nothing to label: open a cloud first");
  }
  return session_->importSuggestions(path);
}

QString AnnotationSupervisor::importLabels(const std::filesystem::path& path) {
  if (!session_->active() && !begin().isEmpty()) {
    return tr("nothing to label: open a cloud first");
  }
  return session_->importLabels(path);
}

void AnnotationSupervisor::setAutosaveInterval(int milliseconds) {
  autosave_->setInterval(std::max(10, milliseconds));
}

QString AnnotationSupervisor::autosaveNow() {
  if (!session_->active()) {
    return {};
  }
  return recovery_.autosave(*session_->source(), session_->document(), session_->documentGeneration(),
                            window_->windowTitle());
}

QString AnnotationSupervisor::recover() {
  try {
    io::LabelledCloud recovered = recovery_.read(session_->classes());
    auto cloud = std::make_shared<const core::PointCloud>(std::move(recovered.cloud));
    end();
    view_->setCloud(cloud);
    if (!begin(std::move(recovered.labels)).isEmpty()) {
      return tr("the recovered cloud is empty");
    }
    emit logLine(tr("Recovered unsaved labels (%n point(s)); save them to keep them", nullptr,
                    static_cast<int>(session_->document().size())));
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSupervisor::trainColorModel() {
  if (!session_->active()) {
    return tr("Annotate a cloud first: label a few apples and some leaves, then train");
  }
  if (trainer_->running()) {
    return tr("A colour model is being trained already");
  }
  const auto& table = session_->classes();
  const auto apple =
      std::find_if(table.entries.begin(), table.entries.end(), [](const auto& e) { return e.name == "apple"; });
  if (apple == table.entries.end()) {
    return tr("The class table has no class 'apple' to learn the fruit colour from");
  }
  const auto& source = session_->source();
  if (!source || !source->hasColors()) {
    return tr("This cloud has no colour to learn from");
  }
  const auto name =
      QStringLiteral("labels-%1.yml").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")));
  if (!trainer_->start(source, session_->document().labels(), table, apple->id, colorModels_ / name.toStdString())) {
    return tr("A colour model is being trained already");
  }
  session_->setStatus(tr("Training the colour model…"));
  return {};
}

}  // namespace pomeseg::widgets
