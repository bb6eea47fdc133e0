/// @brief AnnotationRecovery: unsaved labels autosaved to a recovery folder, offered back at the next start.
#pragma once

#include "engine/annotation/label_document.h"
#include "engine/core/point_cloud.h"
#include "engine/io/label_files.h"

#include <QString>

#include <cstddef>
#include <filesystem>

namespace pomeseg::widgets {

/// The recovery folder holds `labels.pcd` (the cloud with its labels, binary) and `recovery.json` (what it is:
/// point count, source, time). autosave() writes them only when the document changed since the last autosave of
/// the same document; discard() removes them (after a save, or when the operator declines a recovery).
///
/// Threading: GUI thread only (a plain object; the supervisor's timer calls autosave()).
class AnnotationRecovery {
 public:
  /// <app data>/recovery (QStandardPaths::AppDataLocation).
  [[nodiscard]] static std::filesystem::path defaultDirectory();

  explicit AnnotationRecovery(std::filesystem::path directory = defaultDirectory());

  void setDirectory(std::filesystem::path directory) { directory_ = std::move(directory); }
  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }

  /// Writes the recovery files when `document` (of generation `generation`: a new document is another one) has
  /// unsaved edits not yet autosaved. Returns an error message, "" on success or when nothing was due.
  [[nodiscard]] QString autosave(const core::PointCloud& cloud, const annotation::LabelDocument& document,
                                 std::size_t generation, const QString& source);
  /// One line for the operator: what the folder holds ("" when nothing).
  [[nodiscard]] QString description() const;
  /// The recovered cloud with its labels; throws core::InputError (missing, damaged, an unknown class).
  [[nodiscard]] io::LabelledCloud read(const core::ClassTable& table) const;
  /// Removes the recovery files.
  void discard();

 private:
  std::filesystem::path directory_;
  std::size_t generation_ = static_cast<std::size_t>(-1);  ///< of the document last autosaved
  std::size_t edits_ = 0;                                  ///< its edit counter then
};

}  // namespace pomeseg::widgets
