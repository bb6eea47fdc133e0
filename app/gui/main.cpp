// pomeseg: the desktop application.
#include "app/gui/gui_launch.h"
#include "app/gui/gui_options.h"
#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "widgets/view/vtk_message_log.h"
#include "widgets/window/key_bindings.h"

#include <QApplication>
#include <QMetaObject>

#include <cstdio>
#include <cstdlib>

namespace {

/// Exit statuses, as pomeseg-cli's: 1 a failure (no display, a file that cannot be read or written), 2 a bad
/// command line.
constexpr int kFailure = 1;
constexpr int kUsage = 2;

int fail(const QString& message, int status = kFailure) {
  std::fprintf(stderr, "pomeseg: %s\n", qPrintable(message));
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pomeseg;
  // VTK 9.1 on Debian renders through GLX only: without an X display nothing can be drawn.
  const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
  if (qEnvironmentVariableIsEmpty("DISPLAY") && (platform.isEmpty() || platform.startsWith("xcb"))) {
    return fail(
        QStringLiteral("no X display (DISPLAY is not set). pomeseg draws with OpenGL through GLX: run it in a "
                       "desktop session, or headless under 'xvfb-run -a'."));
  }
  QApplication application(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("pomeseg"));
  QApplication::setApplicationName(QStringLiteral("pomeseg"));
  QApplication::setApplicationVersion(QStringLiteral(POMESEG_VERSION));
  QApplication::setDesktopFileName(QStringLiteral("pomeseg"));

  std::optional<app::GuiOptions> options;
  try {
    options = app::parseGuiOptions(QApplication::arguments());
  } catch (const core::InputError& e) {
    return fail(QString::fromStdString(e.reason()) + QStringLiteral(" (see --help)"), kUsage);
  }

  if (options->memoryLimit) {
    core::setMemoryCeiling(*options->memoryLimit, "--memory-limit " + core::formatBytes(*options->memoryLimit));
  }
  if (options->listBindings) {
    const widgets::MainWindow window;  // never shown: its actions, buttons and view carry the bindings
    std::fputs(qPrintable(widgets::keyBindingsMarkdown(widgets::keyBindings(window))), stdout);
    return 0;
  }
  std::unique_ptr<widgets::VtkMessageLog> vtkLog;
  const std::unique_ptr<app::GuiLaunch> launch = app::launchGui(*options, [&vtkLog](widgets::MainWindow& window) {
    vtkLog = std::make_unique<widgets::VtkMessageLog>([&window](widgets::VtkMessageLog::Level level,
                                                                const std::string& text) {
      if (level == widgets::VtkMessageLog::Level::Text) {
        return;
      }
      const QString line =
          QStringLiteral("VTK %1: %2")
              .arg(level == widgets::VtkMessageLog::Level::Error ? QStringLiteral("error") : QStringLiteral("warning"),
                   QString::fromStdString(text).trimmed());
      QMetaObject::invokeMethod(
          &window, [&window, line] { window.log(line); }, Qt::QueuedConnection);
    });
  });
  const int loopStatus = QApplication::exec();
  const int status = launch->batch ? launch->status : loopStatus;
  vtkLog.reset();  // before the window it reports to
  return status;
}
