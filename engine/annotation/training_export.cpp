#include "engine/annotation/training_export.h"

#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_io.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

namespace pomeseg::annotation {
namespace {

/// The table's "things" classes, in id order: COCO categories and YOLO class indices.
std::vector<const core::ClassTable::Entry*> thingClasses(const core::ClassTable& table) {
  std::vector<const core::ClassTable::Entry*> out;
  for (const auto& e : table.entries) {
    if (e.things && e.id != 0) {
      out.push_back(&e);
    }
  }
  return out;
}

nlohmann::json rleJson(const RleMask& rle) {
  return {{"size", {rle.height, rle.width}}, {"counts", compressCounts(rle.counts)}};
}

std::string stemOf(const TrainingView& view) {
  return std::filesystem::path(view.imageFile).stem().string();
}

/// The views' objects worth a training label: a things class, seen in at least one pixel.
template <typename F>
void forEachLabelledObject(const TrainingView& view, const core::ClassTable& table, F f) {
  for (const InstanceInView& o : view.masks.objects) {
    const core::ClassTable::Entry* e = table.find(o.classId);
    if (e != nullptr && e->things && o.visiblePixels > 0) {
      f(o, *e);
    }
  }
}

std::filesystem::path writeCoco(const std::filesystem::path& out, const std::vector<TrainingView>& views,
                                const std::map<std::uint16_t, FruitAttributes>& attributes,
                                const core::ClassTable& table) {
  nlohmann::json images = nlohmann::json::array();
  nlohmann::json annotations = nlohmann::json::array();
  nlohmann::json categories = nlohmann::json::array();
  for (const auto* e : thingClasses(table)) {
    categories.push_back({{"id", e->id}, {"name", e->name}, {"supercategory", "fruit"}});
  }
  int annotationId = 0;
  for (const TrainingView& view : views) {
    const int imageId = view.masks.view + 1;
    images.push_back({{"id", imageId}, {"file_name", view.imageFile}, {"width", view.width}, {"height", view.height}});
    forEachLabelledObject(view, table, [&](const InstanceInView& o, const core::ClassTable::Entry& e) {
      const auto box = o.visible.box();
      nlohmann::json a = {{"id", ++annotationId},
                          {"image_id", imageId},
                          {"category_id", e.id},
                          {"iscrowd", 0},
                          {"segmentation", rleJson(o.visible)},
                          {"area", o.visiblePixels},
                          {"bbox", {box[0], box[1], box[2], box[3]}}};
      nlohmann::json attrs = {{"apple_id", o.instance}, {"visible_fraction", o.visibleFraction()}};
      if (o.amodalPixels > 0) {
        const auto amodalBox = o.amodal.box();
        a["amodal_segmentation"] = rleJson(o.amodal);
        a["amodal_area"] = o.amodalPixels;
        a["amodal_bbox"] = {amodalBox[0], amodalBox[1], amodalBox[2], amodalBox[3]};
      }
      if (const auto it = attributes.find(o.instance); it != attributes.end()) {
        attrs["diameter_mm"] = it->second.diameterMm;
        attrs["diameter_ci_mm"] = {it->second.diameterLowMm, it->second.diameterHighMm};
        attrs["probability"] = it->second.probability;
        attrs["intervals"] = it->second.intervals;
      }
      a["attributes"] = attrs;
      annotations.push_back(std::move(a));
    });
  }
  const nlohmann::json coco = {
      {"info",
       {{"description", "pomeseg: per-view labels propagated from a labelled multi-view map"},
        {"version", "1.0"},
        {"amodal",
         "amodal_segmentation: the whole fruit's projection (its reconstructed sphere), occluded part included"}}},
      {"licenses", nlohmann::json::array()},
      {"images", images},
      {"annotations", annotations},
      {"categories", categories}};
  const std::filesystem::path path = out / "annotations.json";
  io::writeJsonFile(path, coco);
  return path;
}

std::filesystem::path writeVoc(const std::filesystem::path& out, const TrainingView& view,
                               const core::ClassTable& table) {
  std::ostringstream xml;
  xml << "<annotation>\n  <folder>images</folder>\n  <filename>"
      << std::filesystem::path(view.imageFile).filename().string() << "</filename>\n  <size>\n    <width>" << view.width
      << "</width>\n    <height>" << view.height
      << "</height>\n    <depth>3</depth>\n  </size>\n  <segmented>1</segmented>\n";
  forEachLabelledObject(view, table, [&](const InstanceInView& o, const core::ClassTable::Entry& e) {
    const auto b = o.visible.box();
    xml << "  <object>\n    <name>" << e.name << "</name>\n    <pose>Unspecified</pose>\n    <truncated>"
        << (o.visibleFraction() < 0.999 && o.amodalPixels > 0 ? 1 : 0)
        << "</truncated>\n    <difficult>0</difficult>\n    <bndbox>\n      <xmin>" << b[0] + 1
        << "</xmin>\n      <ymin>" << b[1] + 1 << "</ymin>\n      <xmax>" << b[0] + b[2] << "</xmax>\n      <ymax>"
        << b[1] + b[3] << "</ymax>\n    </bndbox>\n  </object>\n";
  });
  xml << "</annotation>\n";
  const std::filesystem::path path = out / (stemOf(view) + ".xml");
  io::writeTextFile(path, xml.str());
  return path;
}

std::filesystem::path writeYolo(const std::filesystem::path& out, const TrainingView& view,
                                const core::ClassTable& table) {
  const auto classes = thingClasses(table);
  std::ostringstream text;
  forEachLabelledObject(view, table, [&](const InstanceInView& o, const core::ClassTable::Entry& e) {
    std::size_t index = 0;
    while (index < classes.size() && classes[index]->id != e.id) {
      ++index;
    }
    const auto b = o.visible.box();
    char line[160];
    std::snprintf(line, sizeof line, "%zu %.6f %.6f %.6f %.6f\n", index, (b[0] + 0.5 * b[2]) / view.width,
                  (b[1] + 0.5 * b[3]) / view.height, static_cast<double>(b[2]) / view.width,
                  static_cast<double>(b[3]) / view.height);
    text << line;
  });
  const std::filesystem::path path = out / (stemOf(view) + ".txt");
  io::writeTextFile(path, text.str());
  return path;
}

void writeMasks(const std::filesystem::path& out, const TrainingView& view,
                std::vector<std::filesystem::path>& written) {
  const std::string stem = stemOf(view);
  written.push_back(out / (stem + "_class.png"));
  io::writeU16Png(written.back(), view.masks.classes);
  written.push_back(out / (stem + "_instance.png"));
  io::writeU16Png(written.back(), view.masks.instances);
  for (const InstanceInView& o : view.masks.objects) {
    if (o.amodalPixels == 0) {
      continue;
    }
    core::ImageU16 amodal(view.masks.classes.width, view.masks.classes.height);
    const std::vector<std::uint8_t> pixels = decodeMask(o.amodal);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      amodal.data[i] = pixels[i] != 0 ? o.instance : 0;
    }
    written.push_back(out / (stem + "_amodal_" + std::to_string(o.instance) + ".png"));
    io::writeU16Png(written.back(), amodal);
  }
  if (std::filesystem::exists(view.imageFile)) {
    const core::ImageRgb8 color = io::readColorImage(view.imageFile);
    if (color.width == view.masks.instances.width && color.height == view.masks.instances.height) {
      written.push_back(out / (stem + "_overlay.png"));
      io::writeColorPng(written.back(), maskOverlay(view.masks, color));
    }
  }
}

}  // namespace

core::ImageRgb8 maskOverlay(const ViewMasks& masks, core::ImageRgb8 image) {
  const int w = image.width;
  const int h = image.height;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint16_t instance = masks.instances.at(u, v);
      if (instance == 0) {
        continue;
      }
      const core::Rgb8 c = core::categoricalColor(instance);
      const std::array<std::uint8_t, 3> tint{c.r, c.g, c.b};
      for (int k = 0; k < 3; ++k) {
        image.at(u, v, k) = static_cast<std::uint8_t>((image.at(u, v, k) + tint[static_cast<std::size_t>(k)]) / 2);
      }
    }
  }
  for (const InstanceInView& o : masks.objects) {
    if (o.amodalPixels == 0) {
      continue;
    }
    const std::vector<std::uint8_t> amodal = decodeMask(o.amodal);
    const auto at = [&](int u, int v) {
      return u >= 0 && v >= 0 && u < w && v < h && amodal[static_cast<std::size_t>(v) * w + u] != 0;
    };
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (at(u, v) && (!at(u - 1, v) || !at(u + 1, v) || !at(u, v - 1) || !at(u, v + 1))) {
          for (int k = 0; k < 3; ++k) {
            image.at(u, v, k) = 255;
          }
        }
      }
    }
  }
  return image;
}

std::optional<TrainingFormat> trainingFormatFromName(const std::string& name) {
  if (name == "coco") {
    return TrainingFormat::Coco;
  }
  if (name == "voc") {
    return TrainingFormat::Voc;
  }
  if (name == "yolo") {
    return TrainingFormat::Yolo;
  }
  if (name == "masks") {
    return TrainingFormat::Masks;
  }
  return std::nullopt;
}

std::vector<std::string> trainingFormatNames() {
  return {"coco", "voc", "yolo", "masks"};
}

std::vector<std::filesystem::path> writeTrainingData(const std::filesystem::path& out, TrainingFormat format,
                                                     const std::vector<TrainingView>& views,
                                                     const std::map<std::uint16_t, FruitAttributes>& attributes,
                                                     const core::ClassTable& table) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    throw core::InputError(out.string(), "cannot be created: " + ec.message());
  }
  std::vector<std::filesystem::path> written;
  switch (format) {
    case TrainingFormat::Coco:
      written.push_back(writeCoco(out, views, attributes, table));
      break;
    case TrainingFormat::Voc:
      for (const auto& v : views) {
        written.push_back(writeVoc(out, v, table));
      }
      break;
    case TrainingFormat::Yolo: {
      std::string names;
      for (const auto* e : thingClasses(table)) {
        names += e->name + "\n";
      }
      written.push_back(out / "classes.txt");
      io::writeTextFile(written.back(), names);
      for (const auto& v : views) {
        written.push_back(writeYolo(out, v, table));
      }
      break;
    }
    case TrainingFormat::Masks:
      for (const auto& v : views) {
        writeMasks(out, v, written);
      }
      break;
  }
  return written;
}

}  // namespace pomeseg::annotation
