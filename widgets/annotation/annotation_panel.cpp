#include "widgets/annotation/annotation_panel.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

namespace pomeseg::widgets {
namespace {

/// A button that triggers `action` (and shows its shortcut in the tooltip).
QPushButton* buttonFor(QAction* action, QWidget* parent, const QString& text) {
  auto* button = new QPushButton(text, parent);
  button->setToolTip(QStringLiteral("%1 (%2)").arg(action->text().remove(QLatin1Char('&')),
                                                   action->shortcut().toString(QKeySequence::NativeText)));
  QObject::connect(button, &QPushButton::clicked, action, &QAction::trigger);
  return button;
}

}  // namespace

AnnotationPanel::AnnotationPanel(AnnotationSession* session, const AnnotationActions& actions, QWidget* parent)
    : QWidget(parent), session_(session) {
  setObjectName(QStringLiteral("AnnotationPanel"));
  using Visibility = AnnotationSession::Visibility;
  using ReviewKind = AnnotationSession::ReviewKind;
  auto* layout = new QVBoxLayout(this);
  enabled_ = new QCheckBox(tr("Annotate the shown cloud"), this);
  enabled_->setToolTip(tr("The left button labels points; middle / right buttons and the wheel move the camera"));
  connect(enabled_, &QCheckBox::toggled, this, &AnnotationPanel::annotateToggled);
  layout->addWidget(enabled_);

  auto* form = new QFormLayout;
  class_ = new QComboBox(this);
  class_->setObjectName(QStringLiteral("AnnotateClass"));
  connect(class_, &QComboBox::currentIndexChanged, this,
          [this] { session_->setCurrentClass(static_cast<std::uint16_t>(class_->currentData().toUInt())); });
  auto* editClasses = new QPushButton(tr("Edit…"), this);
  editClasses->setToolTip(tr("Add, rename, recolour or remove classes; load / save a class table (JSON)"));
  connect(editClasses, &QPushButton::clicked, this, &AnnotationPanel::editClassesRequested);
  auto* classRow = new QHBoxLayout;
  classRow->addWidget(class_, 1);
  classRow->addWidget(editClasses);
  instance_ = new QSpinBox(this);
  instance_->setRange(0, 65535);
  instance_->setToolTip(tr("0 = no instance (leaves, branches, …); the Pick tool takes a point's"));
  connect(instance_, &QSpinBox::valueChanged, this,
          [this](int value) { session_->setCurrentInstance(static_cast<std::uint16_t>(value)); });
  tool_ = new QComboBox(this);
  tool_->setObjectName(QStringLiteral("AnnotateTool"));
  for (const AnnotationSession::Tool tool : allTools()) {
    tool_->addItem(toolName(tool), static_cast<int>(tool));
  }
  connect(tool_, &QComboBox::currentIndexChanged, this,
          [this] { session_->setTool(static_cast<AnnotationSession::Tool>(tool_->currentData().toInt())); });
  radius_ = new QSpinBox(this);
  radius_->setRange(1, 200);
  radius_->setSuffix(tr(" px"));
  connect(radius_, &QSpinBox::valueChanged, this, [this](int value) { session_->setBrushRadius(value); });
  visibleOnly_ = new QCheckBox(tr("Only visible points (Shift: through)"), this);
  connect(visibleOnly_, &QCheckBox::toggled, this, [this](bool on) { session_->setVisibleOnly(on); });
  show_ = new QComboBox(this);
  show_->setObjectName(QStringLiteral("AnnotateShow"));
  show_->addItem(tr("All points"), static_cast<int>(Visibility::All));
  show_->addItem(tr("Unlabelled only (hide labelled)"), static_cast<int>(Visibility::HideLabelled));
  show_->addItem(tr("Only the current class"), static_cast<int>(Visibility::OnlyCurrentClass));
  connect(show_, &QComboBox::currentIndexChanged, this,
          [this] { session_->setVisibility(static_cast<Visibility>(show_->currentData().toInt())); });
  form->addRow(tr("Class"), classRow);
  form->addRow(tr("Instance"), instance_);
  form->addRow(QString(), buttonFor(actions.newInstance, this, tr("New instance")));
  form->addRow(tr("Tool"), tool_);
  form->addRow(tr("Brush radius"), radius_);
  form->addRow(tr("Show"), show_);
  layout->addLayout(form);
  layout->addWidget(visibleOnly_);

  // Instances: merge another into the current one, split the current one in two.
  auto* instances = new QGroupBox(tr("Instances"), this);
  auto* instanceRow = new QHBoxLayout(instances);
  mergeFrom_ = new QSpinBox(instances);
  mergeFrom_->setRange(1, 65535);
  mergeFrom_->setToolTip(tr("The instance to merge into the current one"));
  auto* merge = new QPushButton(tr("Merge into current"), instances);
  connect(merge, &QPushButton::clicked, this, [this] {
    (void)session_->mergeInstance(static_cast<std::uint16_t>(mergeFrom_->value()), session_->currentInstance());
  });
  auto* split = new QPushButton(tr("Split current"), instances);
  split->setToolTip(tr("Divide the current instance in two (two touching apples labelled as one)"));
  connect(split, &QPushButton::clicked, this, [this] {
    const std::uint16_t id = session_->document().newInstanceId();
    if (session_->splitInstance(session_->currentInstance()) > 0) {
      mergeFrom_->setValue(id);  // one click merges them back
    }
  });
  instanceRow->addWidget(mergeFrom_);
  instanceRow->addWidget(merge);
  instanceRow->addWidget(split);
  layout->addWidget(instances);

  // Review: suggested objects or parts, highest association entropy first.
  auto* review = new QGroupBox(tr("Review (highest entropy first)"), this);
  auto* reviewLayout = new QVBoxLayout(review);
  reviewKind_ = new QComboBox(review);
  reviewKind_->setObjectName(QStringLiteral("ReviewKind"));
  reviewKind_->addItem(tr("Suggested objects"), static_cast<int>(ReviewKind::Objects));
  reviewKind_->addItem(tr("Parts (supervoxels)"), static_cast<int>(ReviewKind::Parts));
  connect(reviewKind_, &QComboBox::currentIndexChanged, this,
          [this] { session_->setReviewKind(static_cast<ReviewKind>(reviewKind_->currentData().toInt())); });
  reviewPrev_ = buttonFor(actions.reviewPrevious, review, tr("◀ Previous"));
  reviewNext_ = buttonFor(actions.reviewNext, review, tr("Next ▶"));
  accept_ = buttonFor(actions.accept, review, tr("Accept"));
  acceptAll_ = buttonFor(actions.acceptAll, review, tr("Accept all objects"));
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

  trainColor_ = new QPushButton(tr("Train colour model from these labels"), this);
  trainColor_->setObjectName(QStringLiteral("TrainColorModel"));
  trainColor_->setToolTip(
      tr("Learn the colour of the points labelled apple against every other labelled class "
         "(a few apples and some leaves are enough); the scan pipeline's colour filter then "
         "uses it, and the suggestions show what it keeps"));
  connect(trainColor_, &QPushButton::clicked, this, &AnnotationPanel::trainColorModelRequested);
  layout->addWidget(trainColor_);

  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("AnnotateStatus"));
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);

  connect(session_, &AnnotationSession::stateChanged, this, &AnnotationPanel::refresh);
  connect(session_, &AnnotationSession::classTableChanged, this, &AnnotationPanel::refreshClasses);
  refreshClasses();
}

void AnnotationPanel::refreshClasses() {
  {
    const QSignalBlocker block(class_);
    class_->clear();
    for (const auto& e : session_->classes().entries) {
      QPixmap swatch(12, 12);
      swatch.fill(QColor(e.color.r, e.color.g, e.color.b));
      class_->addItem(QIcon(swatch), QStringLiteral("%1  %2").arg(e.id).arg(QString::fromStdString(e.name)), e.id);
    }
  }
  refresh();
}

void AnnotationPanel::refresh() {
  const QSignalBlocker blockEnabled(enabled_);
  const QSignalBlocker blockClass(class_);
  const QSignalBlocker blockInstance(instance_);
  const QSignalBlocker blockTool(tool_);
  const QSignalBlocker blockRadius(radius_);
  const QSignalBlocker blockVisible(visibleOnly_);
  const QSignalBlocker blockShow(show_);
  const QSignalBlocker blockReview(reviewKind_);
  const AnnotationSession& s = *session_;
  enabled_->setChecked(s.active());
  trainColor_->setEnabled(s.active());
  class_->setCurrentIndex(class_->findData(s.currentClass()));
  instance_->setValue(s.currentInstance());
  tool_->setCurrentIndex(tool_->findData(static_cast<int>(s.tool())));
  radius_->setValue(s.brushRadius());
  visibleOnly_->setChecked(s.visibleOnly());
  show_->setCurrentIndex(show_->findData(static_cast<int>(s.visibility())));
  reviewKind_->setCurrentIndex(reviewKind_->findData(static_cast<int>(s.reviewKind())));
  const int items = static_cast<int>(s.reviewItems().size());
  const bool any = s.active() && items > 0;
  reviewNext_->setEnabled(any && s.reviewIndex() + 1 < items);
  reviewPrev_->setEnabled(any && s.reviewIndex() > 0);
  accept_->setEnabled(any && s.reviewIndex() >= 0);
  acceptAll_->setEnabled(s.active() && s.hasSuggestions());
  reviewStatus_->setText(s.reviewStatus());
  status_->setText(s.status());
  status_->setToolTip(s.visibility() != AnnotationSession::Visibility::All
                          ? tr("%n point(s) hidden", nullptr, static_cast<int>(s.hiddenPoints()))
                          : QString());
}

}  // namespace pomeseg::widgets
