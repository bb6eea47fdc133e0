/// @brief Boxes drawn on images (Supervisely JSON, Pascal VOC XML, COCO JSON): what colour statistics and colour
/// models learn from.
#pragma once

#include "engine/core/image.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::io {

/// The largest coordinate, and the widest or tallest image, a box file may state (pixels): beyond it a file is refused.
inline constexpr std::int64_t kMaxBoxPixels = 1'000'000;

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

/// Reads a Pascal VOC annotation (`<annotation>` with `<size><width><height>`, `<object><name>` and
/// `<bndbox><xmin><ymin><xmax><ymax>`, 1-based pixels as VOC writes them, turned 0-based). `imageName` receives
/// `<filename>` when given. Throws core::InputError naming the file and the object (not XML, no size, a box
/// without four finite numbers).
[[nodiscard]] BoxAnnotation readVocBoxes(const std::filesystem::path& path, std::string* imageName = nullptr);

/// One image of a COCO file, with its boxes (label = the category's name).
struct CocoImageBoxes {
  std::string fileName;  ///< `images[].file_name`, relative to the image folder
  BoxAnnotation boxes;
};
/// Reads the boxes of a COCO detection file (`images`, `annotations` with `image_id`, `category_id`, `bbox`
/// [x, y, w, h], `categories`). Throws core::InputError naming the file and the entry at fault (an annotation of an
/// unknown image or category, a bbox that is not four finite numbers).
[[nodiscard]] std::vector<CocoImageBoxes> readCocoBoxes(const std::filesystem::path& path);

/// An image and its boxes, however they were stored.
struct AnnotatedImage {
  std::filesystem::path image;
  std::filesystem::path annotation;  ///< the file the boxes came from
  BoxAnnotation boxes;
};

/// The image of `annotated`, checked against the size its annotation states (boxes drawn for another size would
/// label the wrong pixels). Throws core::InputError naming the annotation file (and io::readColorImage's errors).
[[nodiscard]] core::ImageRgb8 readAnnotatedImage(const AnnotatedImage& annotated);

/// Every annotated image under `path` (a folder, searched recursively, or one annotation file): Supervisely
/// `X.json` beside `X.png|jpg` (or `ann/X.png.json` with `img/X.png`), VOC `X.xml` beside its image (or
/// `Annotations/` beside `JPEGImages/`), COCO files (`"images"` and `"annotations"`; images beside the file or
/// in `images/`). Sorted by image path. Annotations whose image is missing are skipped and named in `skipped`.
/// Throws core::InputError when `path` does not exist or a file that looks like an annotation is malformed.
[[nodiscard]] std::vector<AnnotatedImage> findAnnotatedImages(const std::filesystem::path& path,
                                                              std::vector<std::string>* skipped = nullptr);

}  // namespace pomeseg::io
