// pomeseg: the desktop application.
#include "app/gui/gui_options.h"
#include "widgets/main_window.h"
#include "widgets/point_cloud_view.h"
#include "widgets/vtk_message_log.h"

#include <QApplication>
#include <QMetaObject>
#include <QTimer>

#include <cstdio>
#include <cstdlib>

namespace {

int fail(const QString& message) {
  std::fprintf(stderr, "pomeseg: %s\n", qPrintable(message));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pomeseg;
  // VTK 9.1 on Debian renders through GLX only: without an X display nothing can be drawn.
  const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
  if (qEnvironmentVariableIsEmpty("DISPLAY") && (platform.isEmpty() || platform.startsWith("xcb"))) {
    return fail(QStringLiteral("no X display (DISPLAY is not set). pomeseg draws with OpenGL through GLX: run it in a "
                               "desktop session, or headless under 'xvfb-run -a'."));
  }
  QApplication application(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("pomeseg"));
  QApplication::setApplicationName(QStringLiteral("pomeseg"));
  QApplication::setApplicationVersion(QStringLiteral(POMESEG_VERSION));
  QApplication::setDesktopFileName(QStringLiteral("pomeseg"));

  QString error;
  bool exitNow = false;
  const auto options = app::parseGuiOptions(QApplication::arguments(), error, exitNow);
  if (!options) {
    return fail(error + QStringLiteral(" (see --help)"));
  }

  widgets::MainWindow window;
  widgets::VtkMessageLog vtkLog([&window](widgets::VtkMessageLog::Level level, const std::string& text) {
    if (level == widgets::VtkMessageLog::Level::Text) {
      return;
    }
    const QString line = QStringLiteral("VTK %1: %2")
                             .arg(level == widgets::VtkMessageLog::Level::Error ? QStringLiteral("error") : QStringLiteral("warning"),
                                  QString::fromStdString(text).trimmed());
    QMetaObject::invokeMethod(&window, [&window, line] { window.log(line); }, Qt::QueuedConnection);
  });

  const bool batch = !options->screenshot.isEmpty();
  window.setBatchMode(batch);
  if (options->colorMode) {
    window.setColorMode(*options->colorMode);
  }
  if (options->pointSize) {
    window.setPointSize(*options->pointSize);
  }
  if (options->viewSize.isValid()) {
    window.view()->setFixedSize(options->viewSize);
  }

  int status = 0;
  if (batch) {
    QObject::connect(&window, &widgets::MainWindow::loadFailed, &application, [&status] {
      status = 1;
      QApplication::exit(1);
    });
    QObject::connect(&window, &widgets::MainWindow::loadFinished, &application, [&window, &options, &status] {
      const QString saveError = window.saveScreenshot(options->screenshot);
      if (!saveError.isEmpty()) {
        std::fprintf(stderr, "pomeseg: %s\n", qPrintable(saveError));
        status = 1;
      }
      QApplication::exit(status);
    });
  }
  window.show();
  if (options->openFile.isEmpty()) {
    widgets::DemoOptions demo;
    demo.preset = options->preset;
    demo.views = options->views;
    demo.seed = options->seed;
    window.openDemo(demo);
  } else {
    window.openFile(options->openFile);
  }
  const int loopStatus = QApplication::exec();
  return batch ? status : loopStatus;
}
