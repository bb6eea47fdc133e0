/// @brief Training data for 2D detectors from propagated view masks: COCO JSON (visible and amodal RLE masks,
/// boxes, fruit attributes), Pascal VOC XML, YOLO text and mask PNGs.
#pragma once

#include "engine/annotation/view_masks.h"
#include "engine/core/point_labels.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::annotation {

enum class TrainingFormat { Coco, Voc, Yolo, Masks };
/// "coco", "voc", "yolo", "masks"; nullopt for another name.
[[nodiscard]] std::optional<TrainingFormat> trainingFormatFromName(const std::string& name);
[[nodiscard]] std::vector<std::string> trainingFormatNames();

/// What is known of an apple beyond its masks (apples.json of the run): the same id in every view and in the 3D labels.
struct FruitAttributes {
  double diameterMm = 0.0;
  double diameterLowMm = 0.0;  ///< 90 % interval
  double diameterHighMm = 0.0;
  double probability = 1.0;  ///< that it is an apple (the segmentation's)
  /// What the interval is (apples.json "intervals"): "posterior" (credible), "assignments" (refit shapes' spread over
  /// the assignments, not a credible interval) or "none".
  std::string intervals = "posterior";
};

/// One view as the export writes it.
struct TrainingView {
  std::string imageFile;  ///< the colour image, relative to the export folder's images (e.g. "color/000003.png")
  int width = 0;
  int height = 0;
  ViewMasks masks;
};

/// `color` (the view's image, same size as the masks) with each instance's visible mask tinted in its colour and each
/// amodal outline drawn white: what a reviewer looks at.
[[nodiscard]] core::ImageRgb8 maskOverlay(const ViewMasks& masks, core::ImageRgb8 color);

/// Writes `views` in `format` under `out` (created) and returns the files written:
/// - coco: `annotations.json` — one image per view (id = view index + 1), categories = the table's "things" classes,
///   one annotation per instance seen in a view (`segmentation` visible RLE, `amodal_segmentation` the whole fruit,
///   `bbox`, `amodal_bbox`, `area`, and `attributes`: `apple_id` (the instance id, the same in every view and in the 3D
///   labels), `visible_fraction`, `diameter_mm`, `diameter_ci_mm`, `probability`);
/// - voc: `<image stem>.xml` per view (visible boxes, 1-based pixels as VOC counts);
/// - yolo: `<image stem>.txt` per view (class index, centre and size over the image size) and `classes.txt`;
/// - masks: `<stem>_class.png` and `<stem>_instance.png` (16-bit ids), `<stem>_amodal_<id>.png` per instance, and
///   `<stem>_overlay.png` (the colour image with the visible masks tinted and the amodal outlines, for review) when
///   the view's colour image is at `imageFile`.
/// Throws core::InputError when `out` cannot be written.
std::vector<std::filesystem::path> writeTrainingData(const std::filesystem::path& out, TrainingFormat format,
                                                     const std::vector<TrainingView>& views,
                                                     const std::map<std::uint16_t, FruitAttributes>& attributes,
                                                     const core::ClassTable& table);

}  // namespace pomeseg::annotation
