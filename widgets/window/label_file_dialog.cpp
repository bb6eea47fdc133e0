#include "widgets/window/label_file_dialog.h"

#include "engine/annotation/label_export.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>
#include <QStringList>

namespace pomeseg::widgets {
namespace {

const QString kLabelDirectoryKey = QStringLiteral("files/labelDirectory");

QString filterEntry(const annotation::LabelFormatInfo& f) {
  return QStringLiteral("%1 (*%2)").arg(QString::fromLatin1(f.description), QString::fromLatin1(f.extension));
}

QString tr(const char* text) {
  return QCoreApplication::translate("LabelFileDialog", text);
}

}  // namespace

QString labelFileFilter(bool import) {
  QStringList entries;
  QStringList readable;
  for (const auto& f : annotation::labelFormats()) {
    entries << filterEntry(f);
    if (f.readable) {
      readable << QStringLiteral("*%1").arg(QString::fromLatin1(f.extension));
    }
  }
  return import ? tr("Labels (%1)").arg(readable.join(QLatin1Char(' '))) : entries.join(QStringLiteral(";;"));
}

QString suggestedLabelPath(const QString& cloudFile, const QString& lastDirectory) {
  const QString extension = QString::fromLatin1(annotation::labelFormats().front().extension);
  if (!cloudFile.isEmpty()) {
    const QFileInfo cloud(cloudFile);
    return cloud.dir().filePath(cloud.completeBaseName() + QStringLiteral("_labels") + extension);
  }
  const QString directory = lastDirectory.isEmpty() ? QDir::homePath() : lastDirectory;
  return QDir(directory).filePath(QStringLiteral("labels") + extension);
}

QString labelPathForFilter(const QString& chosen, const QString& selectedFilter) {
  if (chosen.isEmpty() || annotation::labelFormatOfPath(chosen.toStdString())) {
    return chosen;
  }
  for (const auto& f : annotation::labelFormats()) {
    if (filterEntry(f) == selectedFilter) {
      return QString::fromStdString(annotation::withLabelExtension(chosen.toStdString(), f.format).string());
    }
  }
  return chosen;  // no filter named: the save names the missing format itself
}

QString askLabelSavePath(QWidget* parent, const QString& cloudFile) {
  QSettings settings;
  const QString filters = labelFileFilter(false);
  QString selected = filters.section(QStringLiteral(";;"), 0, 0);
  const QString chosen = QFileDialog::getSaveFileName(
      parent, tr("Save labels"), suggestedLabelPath(cloudFile, settings.value(kLabelDirectoryKey).toString()), filters,
      &selected);
  if (chosen.isEmpty()) {
    return {};
  }
  const QString path = labelPathForFilter(chosen, selected);
  settings.setValue(kLabelDirectoryKey, QFileInfo(path).absolutePath());
  return path;
}

}  // namespace pomeseg::widgets
