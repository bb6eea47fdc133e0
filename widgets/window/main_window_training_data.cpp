// MainWindow's File > Export Training Data: a run's labels as 2D training data for every view of its session.
#include "engine/annotation/run_views.h"
#include "engine/annotation/training_export.h"
#include "engine/core/error.h"
#include "widgets/annotation/annotation_session.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/window/main_window.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QtConcurrent/QtConcurrent>

#include <algorithm>
#include <filesystem>

namespace pomeseg::widgets {

bool MainWindow::exportTrainingData(const QString& format, const QString& folder) {
  const auto trainingFormat = annotation::trainingFormatFromName(format.toStdString());
  const std::filesystem::path shown = currentFile_.toStdString();
  const std::filesystem::path run = shown.parent_path();
  QString why;
  if (!trainingFormat) {
    why = tr("unknown format '%1' (coco, voc, yolo, masks)").arg(format);
  } else if (trainingExport_.isRunning()) {
    why = tr("an export is still running");
  } else if ((shown.filename() != "map.pcd" && shown.filename() != "map_full.pcd") ||
             !std::filesystem::exists(run / "report.json")) {
    why =
        tr("open a run's map first (RUN/map.pcd or RUN/map_full.pcd of a scan's run folder): its report names the "
           "session whose views are labelled");
  }
  if (!why.isEmpty()) {
    log(tr("Training data not exported: %1").arg(why));
    emit trainingDataFailed(why);
    return false;
  }
  // The annotation side's labels when it has labelled this map (some point has a class), else the point estimate.
  std::optional<core::PointLabels> labels;
  if (annotation_ != nullptr) {
    const core::PointLabels& current = annotation_->session()->document().labels();
    if (std::any_of(current.classes.begin(), current.classes.end(), [](std::uint16_t c) { return c != 0; })) {
      labels = current;
    }
  }
  const std::filesystem::path out = folder.toStdString();
  log(tr("Exporting training data (%1) to %2…").arg(format, folder));
  trainingExport_.setFuture(QtConcurrent::run([run, labels, format = *trainingFormat, out] {
    try {
      // The annotation labels the shown map (map.pcd or map_full.pcd); the export checks them against both.
      const annotation::TrainingExport done =
          annotation::exportRunTrainingData(run, {}, labels, format, out, core::ClassTable::standard());
      return std::pair<bool, QString>{
          true, QObject::tr("%1 file(s) for %2 views, %3 instance views, in %4 s (%5 labels)")
                    .arg(done.files.size())
                    .arg(done.views)
                    .arg(done.instanceViews)
                    .arg(done.seconds, 0, 'f', 2)
                    .arg(labels ? QObject::tr("the annotation's") : QObject::tr("the point estimate's"))};
    } catch (const std::exception& e) {
      return std::pair<bool, QString>{false, QString::fromUtf8(e.what())};
    }
  }));
  return true;
}

void MainWindow::chooseTrainingDataExport() {
  bool ok = false;
  const QString format = QInputDialog::getItem(
      this, tr("Export training data"), tr("Format:"),
      {QStringLiteral("coco"), QStringLiteral("voc"), QStringLiteral("yolo"), QStringLiteral("masks")}, 0, false, &ok);
  if (!ok) {
    return;
  }
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Write the training data into"));
  if (!folder.isEmpty() && !exportTrainingData(format, folder)) {
    reportError(tr("Training data not exported"), tr("See the log."));
  }
}

}  // namespace pomeseg::widgets
