/// @brief Boxes drawn on images (Supervisely JSON): what colour statistics and colour models learn from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::io {

/// One axis-aligned box in pixel coordinates (inclusive corners, x right, y down).
struct ImageBox {
  std::string label;        ///< the class ("apple_manual_annot", "TB_manual_annot", …)
  std::string description;  ///< free text (e.g. a monitored fruit's id); may be empty
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
};

/// The boxes of one image and the image size the file states.
struct BoxAnnotation {
  int width = 0;
  int height = 0;
  std::vector<ImageBox> boxes;
};

/// Reads a Supervisely annotation (`size.width/height`, `objects[]` with `classTitle`, `geometryType`
/// "rectangle" and `points.exterior` = [[x0, y0], [x1, y1]]). Objects of other geometry types are skipped;
/// corners are ordered and clipped to the image. Throws core::InputError naming the file and the object at fault
/// (missing, not JSON, no size, a box without two finite corners).
[[nodiscard]] BoxAnnotation readSuperviselyBoxes(const std::filesystem::path& path);

}  // namespace pomeseg::io
