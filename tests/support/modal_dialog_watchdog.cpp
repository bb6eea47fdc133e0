#include "tests/support/modal_dialog_watchdog.h"

#include <QApplication>
#include <QDialog>
#include <QMessageBox>

#include <gtest/gtest.h>

namespace pomeseg::test {

ModalDialogWatchdog::ModalDialogWatchdog(std::chrono::milliseconds bound, QObject* parent)
    : QObject(parent), bound_(bound) {
  connect(&timer_, &QTimer::timeout, this, &ModalDialogWatchdog::check);
  timer_.start(100);
}

void ModalDialogWatchdog::check() {
  QWidget* modal = QApplication::activeModalWidget();
  if (modal == nullptr) {
    watched_.clear();
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (modal != watched_) {
    watched_ = modal;
    since_ = now;
    return;
  }
  if (now - since_ < bound_) {
    return;
  }
  QString text = modal->windowTitle();
  if (const auto* box = qobject_cast<QMessageBox*>(modal)) {
    text += QStringLiteral(": ") + box->text();
  }
  ADD_FAILURE() << "a modal dialog was left open for "
                << std::chrono::duration_cast<std::chrono::seconds>(bound_).count()
                << " s and has been closed by the test watchdog: " << text.toStdString();
  ++closed_;
  watched_.clear();
  if (auto* dialog = qobject_cast<QDialog*>(modal)) {
    dialog->reject();
  } else {
    modal->close();
  }
}

}  // namespace pomeseg::test
