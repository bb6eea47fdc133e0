// AnnotationSupervisor: saving and opening annotation projects (*.pomeseg).
#include "widgets/annotation/annotation_supervisor.h"

#include "widgets/view/point_cloud_view.h"

#include "engine/annotation/label_project.h"
#include "engine/core/error.h"

#include <QMainWindow>

namespace pomeseg::widgets {

QString AnnotationSupervisor::saveProject(const std::filesystem::path& path) {
  if (!active_) {
    return tr("nothing is being annotated");
  }
  try {
    annotation::LabelProject project;
    project.cloud = *source_;
    if (project.cloud.field("part") == nullptr && parts_.size() == project.cloud.size()) {
      // The parts (a scan's supervoxels, or computed for fills) travel with the project.
      project.cloud.fields.push_back({"part", std::vector<float>(parts_.begin(), parts_.end())});
    }
    project.labels = document_.labels();
    project.classes = table_;
    project.suggestions = suggestions_;
    project.source = (suggestionOrigin_.isEmpty() ? window_->windowTitle() : suggestionOrigin_).toStdString();
    project.currentClass = currentClass();
    project.currentInstance = currentInstance();
    annotation::writeLabelProject(path, project);
    savedTo(path, tr("Project"));
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSupervisor::openProject(const std::filesystem::path& path) {
  try {
    annotation::LabelProject project = annotation::readLabelProject(path);
    end();
    if (const QString error = setClassTable(project.classes); !error.isEmpty()) {
      return error;
    }
    auto cloud = std::make_shared<const core::PointCloud>(std::move(project.cloud));
    suggestions_ = std::move(project.suggestions);
    suggestionParts_.clear();
    if (auto field = annotation::partsField(*cloud)) {
      suggestionParts_ = std::move(*field);
    }
    suggestionOrigin_ = QString::fromStdString(project.source);
    view_->setCloud(cloud);
    if (!begin(std::move(project.labels))) {
      return tr("the project's cloud is empty");
    }
    if (project.currentClass != 0) {
      setCurrentClass(project.currentClass);
    }
    setCurrentInstance(project.currentInstance);
    emit logLine(tr("Project %1 opened (%n point(s))", nullptr, static_cast<int>(document_.size()))
                     .arg(QString::fromStdString(path.string())));
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

}  // namespace pomeseg::widgets
