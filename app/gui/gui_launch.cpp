#include "app/gui/gui_launch.h"

#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/view/point_cloud_view.h"

#include <QApplication>
#include <QMessageBox>
#include <QMetaObject>

#include <cstdio>

namespace pomeseg::app {

std::unique_ptr<GuiLaunch> launchGui(const GuiOptions& options,
                                     const std::function<void(widgets::MainWindow&)>& beforeShow) {
  auto launch = std::make_unique<GuiLaunch>();
  launch->window = std::make_unique<widgets::MainWindow>();
  widgets::MainWindow* window = launch->window.get();
  if (beforeShow) {
    beforeShow(*window);
  }
  launch->batch = !options.screenshot.isEmpty();
  window->setBatchMode(launch->batch);
  if (options.colorMode) {
    window->setColorMode(*options.colorMode);
  }
  if (options.pointSize) {
    window->setPointSize(*options.pointSize);
  }
  if (options.viewSize.isValid()) {
    window->view()->setFixedSize(options.viewSize);
  }
  if (launch->batch) {
    GuiLaunch* state = launch.get();
    QObject::connect(window, &widgets::MainWindow::loadFailed, window, [state] {
      state->status = 1;
      QApplication::exit(1);
    });
    QObject::connect(window, &widgets::MainWindow::loadFinished, window, [state, window, out = options.screenshot] {
      const QString saveError = window->saveScreenshot(out);
      if (!saveError.isEmpty()) {
        std::fprintf(stderr, "pomeseg: %s\n", qPrintable(saveError));
        state->status = 1;
      }
      QApplication::exit(state->status);
    });
  }
  window->show();
  // Work a crash (or a quit without saving) left behind is offered before anything else opens.
  if (const QString recovered = window->annotation()->recoveryDescription(); !launch->batch && !recovered.isEmpty()) {
    const auto answer = QMessageBox::question(
        window, QObject::tr("Recover labels"), QObject::tr("%1. Recover them? (No discards them.)").arg(recovered),
        QMessageBox::Yes | QMessageBox::No | QMessageBox::Cancel, QMessageBox::Yes);
    if (answer == QMessageBox::Yes) {
      if (const QString error = window->annotation()->recover(); error.isEmpty()) {
        return launch;
      } else {
        window->log(QObject::tr("Recovery failed: %1").arg(error));
      }
    } else if (answer == QMessageBox::No) {
      window->annotation()->discardRecovery();
    }
  }
  if (options.openFile.isEmpty()) {
    widgets::DemoOptions demo;
    demo.preset = options.preset;
    demo.views = options.views;
    demo.seed = options.seed;
    if (options.sceneGiven) {
      widgets::ScanSettings scan = window->scan()->panel()->settings();
      scan.preset = options.preset;
      scan.views = options.views;
      scan.seed = options.seed;
      window->scan()->panel()->setSettings(scan);
    }
    window->openDemo(demo);
    if (options.scan) {
      window->scan()->start(window->scan()->panel()->settings());
    }
  } else {
    window->openFile(options.openFile);
  }
  return launch;
}

}  // namespace pomeseg::app
