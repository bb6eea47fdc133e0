/// @brief ModalDialogWatchdog: fails the running GUI test and closes a modal dialog that nobody answers within a bound.
#pragma once

#include <QObject>
#include <QPointer>
#include <QTimer>
#include <QWidget>

#include <chrono>

namespace pomeseg::test {

/// A modal dialog opened by the code under test blocks in its own event loop until someone answers it; a test
/// that did not expect it would wait forever (until CTest's timeout). The watchdog polls the application's modal
/// widget from the event loop (nested loops included); one left open longer than `bound` fails the current test
/// with its title and text and is rejected / closed, so the test goes on and ends. Tests that expect a dialog
/// answer it themselves well within the bound.
///
/// Threading: GUI thread only (a QTimer of the thread that creates it).
class ModalDialogWatchdog : public QObject {
 public:
  explicit ModalDialogWatchdog(std::chrono::milliseconds bound, QObject* parent = nullptr);

  /// How many dialogs it had to close (for the test main's summary).
  [[nodiscard]] int closed() const { return closed_; }

 private:
  void check();

  std::chrono::milliseconds bound_;
  QTimer timer_;
  QPointer<QWidget> watched_;
  std::chrono::steady_clock::time_point since_;
  int closed_ = 0;
};

}  // namespace pomeseg::test
