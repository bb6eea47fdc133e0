// MainWindow: the task layouts (View > Scan / Review / Label Layout, Reset Layout): which docks show, where, how big.
#include "widgets/window/main_window.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>

#include <algorithm>

namespace pomeseg::widgets {
namespace {

/// One dock's place in a layout.
struct DockPlace {
  const char* name;
  Qt::DockWidgetArea area;
};

/// The docks each task shows, in their areas (the order stacks them top to bottom within an area); every other dock
/// is hidden. Tabbed pairs are listed in `tabs`.
struct LayoutPlan {
  std::vector<DockPlace> docks;
  std::vector<std::pair<const char*, const char*>> tabs;  ///< second tabbed onto first
  int leftWidth = 0;
  int rightWidth = 0;
  int bottomHeight = 0;
  std::vector<int> rightHeights;  ///< per right dock (untabbed, in order); empty: Qt's split
};

LayoutPlan planFor(TaskLayout layout) {
  switch (layout) {
    case TaskLayout::Scan:
      // The Scan dock has the left column to itself, so Start is above the fold at 1280 × 800; the camera frames sit
      // under the live samples on the right; planners and log share the bottom.
      return {{{"ScanDock", Qt::LeftDockWidgetArea},
               {"SamplerDock", Qt::RightDockWidgetArea},
               {"CameraDock", Qt::RightDockWidgetArea},
               {"PlannersDock", Qt::BottomDockWidgetArea},
               {"LogDock", Qt::BottomDockWidgetArea}},
              {{"PlannersDock", "LogDock"}},
              400,
              340,
              150,
              {320, 260}};  // the chains, and the camera frames side by side with their scale
    case TaskLayout::Review:
      // The apples and their uncertainty: the Apples dock wide on the right over the chains, the cloud's figures
      // tabbed with them.
      return {{{"ApplesDock", Qt::RightDockWidgetArea},
               {"SamplerDock", Qt::RightDockWidgetArea},
               {"CloudDock", Qt::RightDockWidgetArea},
               {"LogDock", Qt::BottomDockWidgetArea}},
              {{"SamplerDock", "CloudDock"}},
              0,
              600,
              110,
              {}};
    case TaskLayout::Label:
      // The Annotate dock gets the right column's height (its tools and labels unclipped), the 2D view review under
      // it in a tab.
      return {{{"AnnotateDock", Qt::RightDockWidgetArea},
               {"ViewReviewDock", Qt::RightDockWidgetArea},
               {"LogDock", Qt::BottomDockWidgetArea}},
              {{"AnnotateDock", "ViewReviewDock"}},
              0,
              340,
              110,
              {}};
  }
  return {};
}

}  // namespace

void MainWindow::applyLayout(TaskLayout layout) {
  const LayoutPlan plan = planFor(layout);
  const QList<QDockWidget*> docks = findChildren<QDockWidget*>();
  const auto find = [&](const char* name) -> QDockWidget* {
    const auto it = std::find_if(docks.begin(), docks.end(),
                                 [&](const QDockWidget* d) { return d->objectName() == QLatin1String(name); });
    return it == docks.end() ? nullptr : *it;
  };
  for (QDockWidget* dock : docks) {
    const bool wanted = std::any_of(plan.docks.begin(), plan.docks.end(),
                                    [&](const DockPlace& p) { return dock->objectName() == QLatin1String(p.name); });
    if (!wanted) {
      dock->hide();
    }
  }
  QList<QDockWidget*> left;
  QList<QDockWidget*> right;
  QList<QDockWidget*> bottom;
  for (const DockPlace& place : plan.docks) {
    QDockWidget* dock = find(place.name);
    if (dock == nullptr) {
      continue;
    }
    dock->setFloating(false);
    addDockWidget(place.area, dock);  // moves it to the end of that area
    dock->show();
    (place.area == Qt::LeftDockWidgetArea ? left : place.area == Qt::RightDockWidgetArea ? right : bottom) << dock;
  }
  for (const auto& [first, second] : plan.tabs) {
    if (QDockWidget* a = find(first); a != nullptr) {
      if (QDockWidget* b = find(second); b != nullptr) {
        tabifyDockWidget(a, b);
        a->raise();
      }
    }
  }
  if (plan.leftWidth > 0 && !left.isEmpty()) {
    resizeDocks({left.front()}, {plan.leftWidth}, Qt::Horizontal);
  }
  if (plan.rightWidth > 0 && !right.isEmpty()) {
    resizeDocks({right.front()}, {plan.rightWidth}, Qt::Horizontal);
  }
  if (!plan.rightHeights.empty() && static_cast<std::size_t>(right.size()) == plan.rightHeights.size()) {
    resizeDocks(right, QList<int>(plan.rightHeights.begin(), plan.rightHeights.end()), Qt::Vertical);
  }
  if (plan.bottomHeight > 0 && !bottom.isEmpty()) {
    resizeDocks({bottom.front()}, {plan.bottomHeight}, Qt::Vertical);
  }
  currentLayout_ = layout;
}

void MainWindow::resetLayout() {
  if (!defaultState_.isEmpty()) {
    restoreState(defaultState_);
  }
  resizeDocks({infoDock_}, {300}, Qt::Horizontal);
  resizeDocks({logDock_}, {140}, Qt::Vertical);
  currentLayout_.reset();
}

void MainWindow::createLayoutActions() {
  viewMenu_->addSeparator();
  const std::pair<TaskLayout, QString> layouts[] = {{TaskLayout::Scan, tr("&Scan Layout")},
                                                    {TaskLayout::Review, tr("Re&view Layout")},
                                                    {TaskLayout::Label, tr("&Label Layout")}};
  int key = 0;
  for (const auto& [layout, text] : layouts) {
    QAction* action = viewMenu_->addAction(text, this, [this, layout] { applyLayout(layout); });
    action->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | static_cast<Qt::Key>(Qt::Key_1 + key++)));
    action->setToolTip(
        tr("Arrange the docks for this task (the others are hidden; View > their names bring them "
           "back)"));
  }
  viewMenu_->addAction(tr("&Reset Layout"), this, &MainWindow::resetLayout)
      ->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_0));
}

}  // namespace pomeseg::widgets
