// AnnotationSession: saving labels in every format, importing labels or a run's suggestions, annotation projects.
#include "engine/annotation/label_export.h"
#include "engine/annotation/label_project.h"
#include "engine/annotation/run_labels.h"
#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"
#include "widgets/annotation/annotation_session.h"

#include <nlohmann/json.hpp>

namespace pomeseg::widgets {

QString AnnotationSession::save(const std::filesystem::path& path) {
  if (!active_) {
    return tr("nothing is being annotated");
  }
  try {
    const auto format = annotation::labelFormatOfPath(path);
    if (!format) {
      return tr("%1: not a label file (.pcd, .ply, .label or .json)").arg(QString::fromStdString(path.string()));
    }
    (void)annotation::writeLabels(path, *format, *source_, document_.labels(), table_);
    document_.markSaved();
    emit logLine(tr("Labels saved to %1").arg(QString::fromStdString(path.string())));
    updateStatus();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSession::importSuggestions(const std::filesystem::path& path) {
  if (!active_) {
    return tr("nothing to label: open a cloud first");
  }
  try {
    io::LabelledCloud labelled = io::readLabelledCloud(path, table_);
    if (!labelled.hadLabels) {
      return QString::fromStdString(path.string() + ": " + io::kNoClassFieldMessage);
    }
    if (const auto problem = io::labelProblem(labelled.labels, source_->size(), table_)) {
      return QString::fromStdString(path.string() + ": " + *problem);
    }
    return setSuggestions(std::move(labelled.labels), {},
                          tr("suggestions %1").arg(QString::fromStdString(path.filename().string())));
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSession::importLabels(const std::filesystem::path& path) {
  if (!active_) {
    return tr("nothing to label: open a cloud first");
  }
  try {
    if (std::filesystem::is_directory(path)) {
      // A run folder: its point estimate becomes suggestions to review and accept.
      annotation::RunLabels run = annotation::pointEstimateLabels(path, table_);
      if (run.labels.size() != source_->size()) {
        return tr("%1: the run's map has %2 points, the shown cloud %3")
            .arg(QString::fromStdString(path.string()))
            .arg(run.labels.size())
            .arg(source_->size());
      }
      return setSuggestions(std::move(run.labels), std::move(run.pointPart),
                            tr("run %1").arg(QString::fromStdString(path.filename().string())));
    }
    core::PointLabels labels = path.extension() == ".label" ? io::readSemanticKittiLabels(path, source_->size(), table_)
                                                            : io::readLabelledCloud(path, table_).labels;
    if (const auto problem = io::labelProblem(labels, source_->size(), table_)) {
      return QString::fromStdString(path.string() + ": " + *problem);
    }
    labels.entropy.clear();
    replaceDocument(std::move(labels));
    if (visibility_ != Visibility::All) {
      applyVisibility();  // the filter follows the imported labels
    } else {
      emit shownChanged();
    }
    emit logLine(tr("Labels loaded from %1").arg(QString::fromStdString(path.string())));
    emit labelsChanged();
    updateStatus();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSession::saveProject(const std::filesystem::path& path, const QString& source) {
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
    project.source = (suggestionOrigin_.isEmpty() ? source : suggestionOrigin_).toStdString();
    project.currentClass = currentClass_;
    project.currentInstance = currentInstance_;
    annotation::writeLabelProject(path, project);
    document_.markSaved();
    emit logLine(tr("Project saved to %1").arg(QString::fromStdString(path.string())));
    updateStatus();
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

QString AnnotationSession::openProject(const std::filesystem::path& path) {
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
    if (const QString problem = begin(cloud, std::move(project.labels)); !problem.isEmpty()) {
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
