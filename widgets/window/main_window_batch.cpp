// MainWindow's File > Open Batch: a batch folder's items in a dock, any item's run shown as a scan's outcome.
#include "widgets/scan/scan_outcome.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/window/batch_panel.h"
#include "widgets/window/main_window.h"

#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QtConcurrent/QtConcurrent>

namespace pomeseg::widgets {

void MainWindow::createBatchDock() {
  batchPanel_ = new BatchPanel(this);
  batchDock_ = new QDockWidget(tr("Batch"), this);
  batchDock_->setObjectName(QStringLiteral("BatchDock"));
  batchDock_->setWidget(batchPanel_);
  addDockWidget(Qt::BottomDockWidgetArea, batchDock_);
  batchDock_->hide();
  viewMenu_->addAction(batchDock_->toggleViewAction());
  connect(batchPanel_, &BatchPanel::loaded, this,
          [this](const QString& folder, int items) { log(tr("Batch %1: %n item(s)", nullptr, items).arg(folder)); });
  connect(batchPanel_, &BatchPanel::failed, this, [this](const QString& folder, const QString& message) {
    log(tr("Batch %1 not shown: %2").arg(folder, message));
    reportError(tr("Batch not opened"), message);
  });
  connect(batchPanel_, &BatchPanel::openRunRequested, this, &MainWindow::openBatchRun);
  connect(&runReader_, &QFutureWatcher<std::pair<std::optional<RunOutcome>, QString>>::finished, this, [this] {
    auto [run, message] = runReader_.result();
    if (!run) {
      log(tr("Run not shown: %1").arg(message));
      reportError(tr("Run not opened"), message);
      emit runFailed(message);
      return;
    }
    if (!scan_->showRun(*run, message)) {
      reportError(tr("Run not opened"), tr("A scan is running; stop it first."));
      emit runFailed(tr("a scan is running"));
      return;
    }
    currentFile_ = runShown_;
    emit runShown(message);
  });
}

void MainWindow::openBatch(const QString& folder) {
  batchDock_->show();
  batchDock_->raise();
  batchPanel_->load(folder);
}

void MainWindow::openBatchRun(const QString& runFolder, const QString& itemId) {
  if (runReader_.isRunning()) {
    log(tr("Still reading a run; try again in a moment"));
    return;
  }
  runShown_ = runFolder + QStringLiteral("/map.pcd");
  log(tr("Opening the run of %1…").arg(itemId));
  const std::filesystem::path run = runFolder.toStdString();
  runReader_.setFuture(QtConcurrent::run([run, itemId]() -> std::pair<std::optional<RunOutcome>, QString> {
    try {
      return {runOutcome(run), itemId};
    } catch (const std::exception& e) {
      return {std::nullopt, QString::fromUtf8(e.what())};
    }
  }));
}

void MainWindow::chooseBatchToOpen() {
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open a batch folder (batch run --out DIR)"));
  if (!folder.isEmpty()) {
    openBatch(folder);
  }
}

}  // namespace pomeseg::widgets
