/// @brief Label files: SemanticKITTI .label and KITTI .bin, PCD / PLY with class and instance fields, class tables.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/io/cloud_writer.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace pomeseg::io {

/// Field names in PCD files (Hitachi SSE / PointXYZRGBL: uint32 `label` = class, `object` = instance).
inline constexpr const char* kPcdClassField = "label";
inline constexpr const char* kPcdInstanceField = "object";
/// Vertex property names in PLY files: CloudCompare (Debian's 2.11) loads a PLY property as a scalar field only when
/// its name starts with `scalar_` (it drops `class`, `label`, `entropy` silently), and saves them back as floats.
inline constexpr const char* kPlyClassField = "scalar_class";
inline constexpr const char* kPlyInstanceField = "scalar_instance";
inline constexpr const char* kPlyEntropyField = "scalar_entropy";
inline constexpr const char* kEntropyField = "entropy";

/// Why `labels` do not fit a cloud of `points` points and `table` (count mismatch, an unknown
/// class id, a NaN entropy), or nullopt.
[[nodiscard]] std::optional<std::string> labelProblem(const core::PointLabels& labels, std::size_t points,
                                                      const core::ClassTable& table);

/// SemanticKITTI: one little-endian uint32 per point, class in the lower 16 bits, instance in
/// the upper 16. Written atomically.
void writeSemanticKittiLabels(const std::filesystem::path& path, const core::PointLabels& labels);
/// Reads and validates against the cloud's `points` and `table`; throws core::InputError naming
/// the file (missing, size not 4 × points, unknown class id). No entropy.
[[nodiscard]] core::PointLabels readSemanticKittiLabels(const std::filesystem::path& path, std::size_t points,
                                                        const core::ClassTable& table);

/// KITTI velodyne layout: float32 x, y, z, intensity per point, little-endian, no header. The
/// intensity is the colour's luminance in [0, 1] (0 without colour). Every point is written, NaN
/// included, so that the order matches the .label beside it.
void writeKittiBin(const std::filesystem::path& path, const core::PointCloud& cloud);
/// Reads x, y, z (intensity becomes an "intensity" field); throws core::InputError when the size
/// is not a multiple of 16 bytes or the file is missing / empty.
[[nodiscard]] core::PointCloud readKittiBin(const std::filesystem::path& path);

/// Writes the cloud with its labels as fields: PCD `label` (uint32 class) and `object` (uint32
/// instance) and `entropy` (float) when known; PLY `scalar_class`, `scalar_instance` (uint) and `scalar_entropy`. Other
/// fields of the cloud named like these are replaced. Atomic; throws core::InputError.
void writeLabelledCloud(const std::filesystem::path& path, const core::PointCloud& cloud,
                        const core::PointLabels& labels, CloudEncoding encoding = CloudEncoding::Binary);

struct LabelledCloud {
  core::PointCloud cloud;    ///< without the label fields
  core::PointLabels labels;  ///< unlabelled where the file has no class field
  bool hadLabels = false;    ///< the file had a class field
};

/// Reads a PCD or PLY file and its label fields — the class from `label`, `class`, `scalar_class` or `scalar_label`;
/// the instance from `object`, `instance`, `scalar_instance` or `scalar_object`; the entropy from `entropy` or
/// `scalar_entropy` (whole-number floats as CloudCompare saves them are ids too) — validated against `table`
/// (non-integer or unknown ids → core::InputError naming the point). `keepNonFinite`: NaN points stay, one label
/// each (an organised cloud whose .label covers every point); otherwise they are dropped with their labels.
[[nodiscard]] LabelledCloud readLabelledCloud(const std::filesystem::path& path, const core::ClassTable& table,
                                              bool keepNonFinite = false);

/// What a file without a class field is told (the names readLabelledCloud accepts).
inline constexpr const char* kNoClassFieldMessage =
    "has no class field: readable names are 'label' or 'class' (PCD, PLY) and 'scalar_class' or 'scalar_label' "
    "(PLY as CloudCompare saves it)";

/// A class table as JSON: {"classes": [{"id", "name", "color": [r,g,b], "things"?}]}.
[[nodiscard]] core::ClassTable readClassTable(const std::filesystem::path& path);
void writeClassTable(const std::filesystem::path& path, const core::ClassTable& table);
/// The same as JSON values (`source` names the document in errors).
[[nodiscard]] core::ClassTable classTableFromJson(const nlohmann::json& json, const std::string& source);
[[nodiscard]] nlohmann::json classTableJson(const core::ClassTable& table);

}  // namespace pomeseg::io
