/// @brief The label file formats (SemanticKITTI, labelled PCD / PLY, apples.json): one list and one writer for the
/// CLI's export and the GUI's Save Labels.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::annotation {

enum class LabelFormat { Pcd, Ply, SemanticKitti, ApplesJson };

struct LabelFormatInfo {
  LabelFormat format;
  const char* name;         ///< as `pomeseg-cli export --format` spells it
  const char* description;  ///< for file dialogs
  const char* extension;    ///< of the main file, with the dot
  bool readable;            ///< labels can be imported back from it (apples.json cannot)
};

/// Every format, in the order menus list them (docs/labels.md describes each).
[[nodiscard]] const std::vector<LabelFormatInfo>& labelFormats();
[[nodiscard]] std::optional<LabelFormat> labelFormatFromName(const std::string& name);
/// The format a file name's extension implies (.pcd, .ply, .label, .json), or nullopt.
[[nodiscard]] std::optional<LabelFormat> labelFormatOfPath(const std::filesystem::path& path);

/// `path` with the format's extension (a known label extension is replaced, anything else kept and extended).
[[nodiscard]] std::filesystem::path withLabelExtension(std::filesystem::path path, LabelFormat format);

struct LabelWriteOptions {
  /// SemanticKITTI: also the cloud as a binary PCD beside the .label / .bin (a run export's map, in the same order).
  bool cloudBeside = false;
};

/// Writes `labels` of `cloud` as `format` at `path` (its extension set by withLabelExtension): SemanticKITTI writes
/// PATH.label with the KITTI PATH.bin beside it; PCD / PLY a labelled cloud; apples.json a least-squares sphere per
/// apple instance. Every write is atomic. Returns the files written; throws core::InputError (folder missing, …).
std::vector<std::filesystem::path> writeLabels(const std::filesystem::path& path, LabelFormat format,
                                               const core::PointCloud& cloud, const core::PointLabels& labels,
                                               const core::ClassTable& table, const LabelWriteOptions& options = {});

}  // namespace pomeseg::annotation
