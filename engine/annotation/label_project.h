/// @brief Annotation projects: the cloud, its labels, the class table and the segmentation's suggestions saved and
/// reopened together.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace pomeseg::annotation {

/// Everything needed to go on annotating later.
struct LabelProject {
  core::PointCloud cloud;  ///< the points as opened (colours and other fields, e.g. "part", kept)
  core::PointLabels labels;
  core::ClassTable classes = core::ClassTable::standard();
  std::optional<core::PointLabels> suggestions;  ///< pre-labels with their entropy (a segmentation)
  std::string source;                            ///< what the cloud came from (shown to the operator)
  std::uint16_t currentClass = 0;
  std::uint16_t currentInstance = 0;
};

/// Writes `path` (a JSON document, conventionally *.pomeseg) and beside it `<stem>.cloud.<g>.pcd`
/// (binary, the cloud with `label` / `object` and the suggestions' `entropy`) and, with
/// suggestions, `<stem>.suggestions.<g>.label` (SemanticKITTI), g the save's generation. The data
/// files are written first under new names and the JSON last, atomically, naming them; the
/// previous generation's files are removed after. A save killed at any moment leaves the previous
/// project whole. Throws core::InputError.
void writeLabelProject(const std::filesystem::path& path, const LabelProject& project);

/// Reads and validates a project (format, the data files, counts and class ids against the
/// project's class table); throws core::InputError naming the file at fault. The data files must
/// be plain names beside the project (no path, no link out of its folder).
[[nodiscard]] LabelProject readLabelProject(const std::filesystem::path& path);

}  // namespace pomeseg::annotation
