/// @brief AnnotationPanel: the Annotate dock's controls, mirroring an AnnotationSession (it keeps no state of its own).
#pragma once

#include "widgets/annotation/annotation_session.h"

#include <QWidget>

#include <utility>
#include <vector>

class QAction;
class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace pomeseg::widgets {

/// The Label menu's window-wide actions (their shortcuts work whichever dock has focus); the panel's buttons
/// trigger them, and their tooltips show the shortcuts.
struct AnnotationActions {
  QAction* newInstance = nullptr;
  std::vector<std::pair<AnnotationSession::Tool, QAction*>> tools;
  QAction* hideLabelled = nullptr;
  QAction* onlyCurrentClass = nullptr;
  QAction* reviewNext = nullptr;
  QAction* reviewPrevious = nullptr;
  QAction* accept = nullptr;
  QAction* acceptAll = nullptr;
};

/// Every control sets the session; every change of the session (stateChanged, classTableChanged) is shown again.
///
/// Threading: GUI thread only.
class AnnotationPanel : public QWidget {
  Q_OBJECT

 public:
  AnnotationPanel(AnnotationSession* session, const AnnotationActions& actions, QWidget* parent = nullptr);

 signals:
  /// The "Annotate the shown cloud" box (the supervisor starts annotating the view's cloud, or ends).
  void annotateToggled(bool on);
  void editClassesRequested();
  /// "Train colour model from these labels".
  void trainColorModelRequested();

 private:
  void refresh();
  void refreshClasses();

  AnnotationSession* session_;
  QCheckBox* enabled_ = nullptr;
  QComboBox* class_ = nullptr;
  QSpinBox* instance_ = nullptr;
  QComboBox* tool_ = nullptr;
  QSpinBox* radius_ = nullptr;
  QCheckBox* visibleOnly_ = nullptr;
  QComboBox* show_ = nullptr;
  QSpinBox* mergeFrom_ = nullptr;
  QComboBox* reviewKind_ = nullptr;
  QPushButton* reviewPrev_ = nullptr;
  QPushButton* reviewNext_ = nullptr;
  QPushButton* accept_ = nullptr;
  QPushButton* acceptAll_ = nullptr;
  QLabel* reviewStatus_ = nullptr;
  QLabel* status_ = nullptr;
  QPushButton* trainColor_ = nullptr;
};

}  // namespace pomeseg::widgets
