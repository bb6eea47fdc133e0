#include "widgets/view/wheel_guard.h"

#include <QAbstractScrollArea>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QEvent>
#include <QScrollBar>
#include <QWidget>

namespace pomeseg::widgets {
namespace {

/// Passes wheel events of unfocused fields to their parent (one filter per root, owned by it).
class WheelGuard : public QObject {
 public:
  using QObject::QObject;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() != QEvent::Wheel) {
      return false;
    }
    auto* field = qobject_cast<QWidget*>(watched);
    if (field == nullptr || field->hasFocus()) {
      return false;
    }
    // Qt does not pass a sent (non-spontaneous) wheel event up to the parents: hand it to the scroll area round the
    // field, if any.
    for (QWidget* up = field->parentWidget(); up != nullptr; up = up->parentWidget()) {
      if (auto* area = qobject_cast<QAbstractScrollArea*>(up); area != nullptr) {
        QCoreApplication::sendEvent(area->viewport(), event);
        break;
      }
    }
    return true;
  }
};

template <typename Field>
void guardAll(QWidget* root, QObject* guard) {
  for (Field* field : root->findChildren<Field*>()) {
    if (qobject_cast<QScrollBar*>(field) != nullptr) {
      continue;  // a scroll bar inside the panel scrolls its own view
    }
    field->setFocusPolicy(Qt::StrongFocus);
    field->installEventFilter(guard);
  }
}

}  // namespace

void guardWheel(QWidget* root) {
  if (root == nullptr) {
    return;
  }
  auto* guard = new WheelGuard(root);
  guardAll<QAbstractSpinBox>(root, guard);
  guardAll<QComboBox>(root, guard);
  guardAll<QAbstractSlider>(root, guard);
}

}  // namespace pomeseg::widgets
