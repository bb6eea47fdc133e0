// GoogleTest main for GUI tests: a real QApplication on the X display (run under xvfb-run -a),
// isolated settings, VTK's error output captured so tests can fail on it, and a watchdog on modal dialogs.
#include "tests/support/gui_test_main.h"

#include "tests/support/modal_dialog_watchdog.h"

#include <QApplication>
#include <QDir>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace pomeseg::test {
namespace {
std::unique_ptr<widgets::VtkMessageLog> vtkLog;
}

const widgets::VtkMessageLog& vtkMessages() {
  return *vtkLog;
}

void VtkCleanTest::SetUp() {
  errorsBefore_ = vtkLog->errors();
}

void VtkCleanTest::TearDown() {
  EXPECT_EQ(vtkLog->errors(), errorsBefore_) << "VTK reported an error during the test: " << vtkLog->lastError();
}

namespace {
/// Labels autosaved by an earlier test would make the next window offer a recovery.
void removeRecoveredWork() {
  std::error_code ec;
  std::filesystem::remove_all(
      std::filesystem::path(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString()) /
          "recovery",
      ec);
}
}  // namespace

void WindowTest::SetUp() {
  VtkCleanTest::SetUp();
  QSettings().clear();
  removeRecoveredWork();
}

void WindowTest::TearDown() {
  QSettings().clear();
  removeRecoveredWork();
  VtkCleanTest::TearDown();
}

}  // namespace pomeseg::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) {
    return RUN_ALL_TESTS();  // test discovery: no display needed
  }
  if (std::getenv("DISPLAY") == nullptr) {
    std::cerr << "GUI tests need an X display: run them under xvfb-run -a\n";
    return 1;
  }
  QStandardPaths::setTestModeEnabled(true);  // nothing goes to the user's folders
  QApplication app(argc, argv);
  // CTest runs test processes in parallel: each gets its own settings folder.
  const QTemporaryDir settingsDir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settingsDir.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir.path());
  QApplication::setOrganizationName(QStringLiteral("pomeseg-tests"));
  // CTest runs test processes in parallel, and the app data folder (autosaved labels) is per application name:
  // each process gets its own, so one test's clean-up never removes another's recovery files.
  QApplication::setApplicationName(QStringLiteral("pomeseg-tests-%1").arg(QApplication::applicationPid()));
  pomeseg::test::vtkLog = std::make_unique<pomeseg::widgets::VtkMessageLog>([](auto level, const std::string& text) {
    if (level != pomeseg::widgets::VtkMessageLog::Level::Text) {
      std::cerr << "VTK: " << text << '\n';
    }
  });
  // No test waits on a dialog without a bound: one left open this long fails the test and is closed.
  const pomeseg::test::ModalDialogWatchdog watchdog(std::chrono::seconds(20));
  const int status = RUN_ALL_TESTS();
  pomeseg::test::vtkLog.reset();
  QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
  return status;
}
