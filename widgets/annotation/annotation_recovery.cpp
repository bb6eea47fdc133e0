#include "widgets/annotation/annotation_recovery.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QStandardPaths>

#include <nlohmann/json.hpp>

namespace pomeseg::widgets {

std::filesystem::path AnnotationRecovery::defaultDirectory() {
  return std::filesystem::path(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString()) /
         "recovery";
}

AnnotationRecovery::AnnotationRecovery(std::filesystem::path directory) : directory_(std::move(directory)) {}

QString AnnotationRecovery::autosave(const core::PointCloud& cloud, const annotation::LabelDocument& document,
                                     std::size_t generation, const QString& source) {
  if (!document.modified() || (generation == generation_ && document.edits() == edits_)) {
    return {};
  }
  try {
    std::error_code ec;
    std::filesystem::create_directories(directory_, ec);
    io::writeLabelledCloud(directory_ / "labels.pcd", cloud, document.labels(), io::CloudEncoding::Binary);
    io::writeJsonFile(directory_ / "recovery.json",
                      {{"format", "pomeseg-recovery"},
                       {"points", document.size()},
                       {"source", source.toStdString()},
                       {"saved_at", QDateTime::currentDateTime().toString(Qt::ISODate).toStdString()}});
    generation_ = generation;
    edits_ = document.edits();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationRecovery::description() const {
  std::error_code ec;
  if (!std::filesystem::exists(directory_ / "labels.pcd", ec)) {
    return {};
  }
  try {
    const nlohmann::json j = io::readJsonFile(directory_ / "recovery.json");
    const std::string source = j.value("source", std::string());
    return QCoreApplication::translate("AnnotationRecovery", "Unsaved labels of %1 points%2, autosaved %3")
        .arg(j.value("points", 0))
        .arg(source.empty() ? QString() : QStringLiteral(" (%1)").arg(QString::fromStdString(source)))
        .arg(QString::fromStdString(j.value("saved_at", std::string())));
  } catch (const core::InputError&) {
    return QCoreApplication::translate("AnnotationRecovery", "Unsaved labels (no description)");
  }
}

io::LabelledCloud AnnotationRecovery::read(const core::ClassTable& table) const {
  return io::readLabelledCloud(directory_ / "labels.pcd", table);
}

void AnnotationRecovery::discard() {
  std::error_code ec;
  std::filesystem::remove(directory_ / "labels.pcd", ec);
  std::filesystem::remove(directory_ / "recovery.json", ec);
  generation_ = static_cast<std::size_t>(-1);
}

}  // namespace pomeseg::widgets
