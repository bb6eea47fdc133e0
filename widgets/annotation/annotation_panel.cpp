// The Annotate dock's controls and the Label menu of AnnotationSupervisor (its behaviour is in
// annotation_supervisor.cpp, annotation_tools.cpp and annotation_review.cpp).
#include "widgets/annotation/annotation_supervisor.h"

#include "widgets/annotation/class_table_dialog.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace pomeseg::widgets {
namespace {

/// A window-wide action (works whichever dock has focus, also when the Annotate tab is hidden).
QAction* windowAction(QMainWindow* window, QMenu* menu, const QString& text, const QKeySequence& key) {
  auto* action = new QAction(text, window);
  action->setShortcut(key);
  window->addAction(action);
  menu->addAction(action);
  return action;
}

/// A button that triggers `action` (and shows its shortcut in the tooltip).
QPushButton* buttonFor(QAction* action, QWidget* parent, const QString& text) {
  auto* button = new QPushButton(text, parent);
  button->setToolTip(QStringLiteral("%1 (%2)").arg(action->text().remove(QLatin1Char('&')),
                                                   action->shortcut().toString(QKeySequence::NativeText)));
  QObject::connect(button, &QPushButton::clicked, action, &QAction::trigger);
  return button;
}

}  // namespace

void AnnotationSupervisor::buildPanel(QWidget* panel) {
  QMenu* menu = new QMenu(tr("&Label"), window_);
  const QList<QAction*> menus = window_->menuBar()->actions();
  window_->menuBar()->insertMenu(menus.isEmpty() ? nullptr : menus.back(), menu);  // before Help

  auto* layout = new QVBoxLayout(panel);
  enabled_ = new QCheckBox(tr("Annotate the shown cloud"), panel);
  enabled_->setToolTip(tr("The left button labels points; middle / right buttons and the wheel move the camera"));
  layout->addWidget(enabled_);
  auto* form = new QFormLayout;
  class_ = new QComboBox(panel);
  class_->setObjectName(QStringLiteral("AnnotateClass"));
  auto* editClasses = new QPushButton(tr("Edit…"), panel);
  editClasses->setToolTip(tr("Add, rename, recolour or remove classes; load / save a class table (JSON)"));
  connect(editClasses, &QPushButton::clicked, this, &AnnotationSupervisor::editClasses);
  auto* classRow = new QHBoxLayout;
  classRow->addWidget(class_, 1);
  classRow->addWidget(editClasses);
  instance_ = new QSpinBox(panel);
  instance_->setRange(0, 65535);
  instance_->setToolTip(tr("0 = no instance (leaves, branches, …); the Pick tool takes a point's"));
  QAction* newInstance = windowAction(window_, menu, tr("&New Instance"), QKeySequence(Qt::Key_N));
  connect(newInstance, &QAction::triggered, this, [this] { instance_->setValue(document_.newInstanceId()); });
  newInstance_ = buttonFor(newInstance, panel, tr("New instance"));
  tool_ = new QComboBox(panel);
  tool_->setObjectName(QStringLiteral("AnnotateTool"));
  tool_->addItems({tr("Brush"), tr("Box"), tr("Lasso"), tr("Supervoxel fill"), tr("Region fill"), tr("Pick (eyedropper)")});
  menu->addSeparator();
  const std::array<std::pair<Tool, int>, 6> toolKeys{{{Tool::Brush, Qt::Key_B},
                                                      {Tool::Box, Qt::Key_X},
                                                      {Tool::Lasso, Qt::Key_L},
                                                      {Tool::SupervoxelFill, Qt::Key_F},
                                                      {Tool::RegionFill, Qt::Key_G},
                                                      {Tool::Pick, Qt::Key_I}}};
  for (const auto& [tool, key] : toolKeys) {
    QAction* a = windowAction(window_, menu, tool_->itemText(static_cast<int>(tool)), QKeySequence(key));
    connect(a, &QAction::triggered, this, [this, tool = tool] { setTool(tool); });
  }
  radius_ = new QSpinBox(panel);
  radius_->setRange(1, 200);
  radius_->setValue(20);
  radius_->setSuffix(tr(" px"));
  visibleOnly_ = new QCheckBox(tr("Only visible points (Shift: through)"), panel);
  visibleOnly_->setChecked(true);
  show_ = new QComboBox(panel);
  show_->setObjectName(QStringLiteral("AnnotateShow"));
  show_->addItems({tr("All points"), tr("Unlabelled only (hide labelled)"), tr("Only the current class")});
  connect(show_, &QComboBox::currentIndexChanged, this, [this] {
    if (active_) {
      applyVisibility();
      updateState();
    }
  });
  connect(class_, &QComboBox::currentIndexChanged, this, [this] {
    if (active_ && visibility() == Visibility::OnlyCurrentClass) {
      applyVisibility();
    }
  });
  menu->addSeparator();
  QAction* hideLabelled = windowAction(window_, menu, tr("&Hide Labelled Points"), QKeySequence(Qt::Key_H));
  connect(hideLabelled, &QAction::triggered, this, [this] {
    setVisibility(visibility() == Visibility::HideLabelled ? Visibility::All : Visibility::HideLabelled);
  });
  QAction* onlyClass = windowAction(window_, menu, tr("Show Only the &Current Class"), QKeySequence(Qt::SHIFT | Qt::Key_H));
  connect(onlyClass, &QAction::triggered, this, [this] {
    setVisibility(visibility() == Visibility::OnlyCurrentClass ? Visibility::All : Visibility::OnlyCurrentClass);
  });
  form->addRow(tr("Class"), classRow);
  form->addRow(tr("Instance"), instance_);
  form->addRow(QString(), newInstance_);
  form->addRow(tr("Tool"), tool_);
  form->addRow(tr("Brush radius"), radius_);
  form->addRow(tr("Show"), show_);
  layout->addLayout(form);
  layout->addWidget(visibleOnly_);

  // Instances: merge another into the current one, split the current one in two.
  auto* instances = new QGroupBox(tr("Instances"), panel);
  auto* instanceRow = new QHBoxLayout(instances);
  mergeFrom_ = new QSpinBox(instances);
  mergeFrom_->setRange(1, 65535);
  mergeFrom_->setToolTip(tr("The instance to merge into the current one"));
  auto* merge = new QPushButton(tr("Merge into current"), instances);
  connect(merge, &QPushButton::clicked, this, [this] {
    (void)mergeInstance(static_cast<std::uint16_t>(mergeFrom_->value()), currentInstance());
  });
  auto* split = new QPushButton(tr("Split current"), instances);
  split->setToolTip(tr("Divide the current instance in two (two touching apples labelled as one)"));
  connect(split, &QPushButton::clicked, this, [this] { (void)splitInstance(currentInstance()); });
  instanceRow->addWidget(mergeFrom_);
  instanceRow->addWidget(merge);
  instanceRow->addWidget(split);
  layout->addWidget(instances);

  // Review: suggested objects or parts, highest association entropy first.
  auto* review = new QGroupBox(tr("Review (highest entropy first)"), panel);
  auto* reviewLayout = new QVBoxLayout(review);
  reviewKind_ = new QComboBox(review);
  reviewKind_->setObjectName(QStringLiteral("ReviewKind"));
  reviewKind_->addItems({tr("Suggested objects"), tr("Parts (supervoxels)")});
  connect(reviewKind_, &QComboBox::currentIndexChanged, this, [this] { rebuildReview(); });
  menu->addSeparator();
  QAction* next = windowAction(window_, menu, tr("Review &Next"), QKeySequence(Qt::Key_BracketRight));
  QAction* previous = windowAction(window_, menu, tr("Review &Previous"), QKeySequence(Qt::Key_BracketLeft));
  QAction* accept = windowAction(window_, menu, tr("&Accept Item"), QKeySequence(Qt::Key_Y));
  QAction* acceptAll = windowAction(window_, menu, tr("Accept All &Objects"), QKeySequence(Qt::SHIFT | Qt::Key_Y));
  connect(next, &QAction::triggered, this, [this] { (void)reviewNext(); });
  connect(previous, &QAction::triggered, this, [this] { (void)reviewPrevious(); });
  connect(accept, &QAction::triggered, this, [this] { (void)acceptReviewItem(); });
  connect(acceptAll, &QAction::triggered, this, [this] { (void)acceptAllObjects(); });
  reviewPrev_ = buttonFor(previous, review, tr("◀ Previous"));
  reviewNext_ = buttonFor(next, review, tr("Next ▶"));
  accept_ = buttonFor(accept, review, tr("Accept"));
  acceptAll_ = buttonFor(acceptAll, review, tr("Accept all objects"));
  reviewStatus_ = new QLabel(review);
  reviewStatus_->setObjectName(QStringLiteral("ReviewStatus"));
  reviewStatus_->setWordWrap(true);
  auto* navigation = new QHBoxLayout;
  navigation->addWidget(reviewPrev_);
  navigation->addWidget(reviewNext_);
  auto* accepting = new QHBoxLayout;
  accepting->addWidget(accept_);
  accepting->addWidget(acceptAll_);
  reviewLayout->addWidget(reviewKind_);
  reviewLayout->addLayout(navigation);
  reviewLayout->addLayout(accepting);
  reviewLayout->addWidget(reviewStatus_);
  layout->addWidget(review);

  status_ = new QLabel(tr("Open a cloud or scan, then tick Annotate."), panel);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);
}

void AnnotationSupervisor::editClasses() {
  ClassTableDialog dialog(table_, active_ ? &document_.labels() : nullptr, window_);
  if (dialog.exec() == QDialog::Accepted) {
    if (const QString error = setClassTable(dialog.table()); !error.isEmpty()) {
      emit logLine(tr("Class list not changed: %1").arg(error));
    } else {
      emit logLine(tr("Class list: %n class(es)", nullptr, static_cast<int>(table_.entries.size())));
    }
  }
}

}  // namespace pomeseg::widgets
