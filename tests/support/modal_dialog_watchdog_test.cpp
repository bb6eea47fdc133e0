// The GUI test main's watchdog: a modal dialog nobody answers fails the test and is closed, so nothing hangs.
#include "tests/support/modal_dialog_watchdog.h"

#include "tests/support/gui_test_main.h"

#include <QElapsedTimer>
#include <QMessageBox>

#include <gtest/gtest-spi.h>

namespace pomeseg::test {
namespace {

TEST(ModalDialogWatchdog, AnUnansweredDialogFailsTheTestAndIsClosed) {
  const ModalDialogWatchdog watchdog(std::chrono::milliseconds(300));
  QElapsedTimer timer;
  timer.start();
  int result = -1;
  EXPECT_NONFATAL_FAILURE(
      {
        QMessageBox box(QMessageBox::Warning, QStringLiteral("Probe"), QStringLiteral("nobody answers this"));
        result = box.exec();  // would block forever without the watchdog
      },
      "nobody answers this");
  EXPECT_EQ(watchdog.closed(), 1);
  EXPECT_LT(timer.elapsed(), 10000) << "closed after its bound, not at a test timeout";
  EXPECT_NE(result, QMessageBox::Ok);
}

}  // namespace
}  // namespace pomeseg::test
