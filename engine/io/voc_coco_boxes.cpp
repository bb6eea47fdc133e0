// Pascal VOC (XML) and COCO (JSON) box readers, declared in box_annotations.h.
#include "engine/core/error.h"
#include "engine/io/box_annotations.h"
#include "engine/io/json_file.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tinyxml2.h>

namespace pomeseg::io {
namespace {

constexpr std::uintmax_t kMaxAnnotationBytes = 256U << 20U;  // COCO files of large datasets are big

/// Orders and clips a box to the image.
ImageBox clippedBox(std::string label, double ax, double ay, double bx, double by, int width, int height) {
  ImageBox box;
  box.label = std::move(label);
  const auto px = [](double v) { return static_cast<int>(std::lround(v)); };
  box.x0 = std::clamp(px(std::min(ax, bx)), 0, width - 1);
  box.x1 = std::clamp(px(std::max(ax, bx)), 0, width - 1);
  box.y0 = std::clamp(px(std::min(ay, by)), 0, height - 1);
  box.y1 = std::clamp(px(std::max(ay, by)), 0, height - 1);
  return box;
}

double xmlNumber(const tinyxml2::XMLElement* parent, const char* name, const std::string& subject) {
  const tinyxml2::XMLElement* e = parent == nullptr ? nullptr : parent->FirstChildElement(name);
  double v = 0.0;
  if (e == nullptr || e->QueryDoubleText(&v) != tinyxml2::XML_SUCCESS || !std::isfinite(v) ||
      std::abs(v) > static_cast<double>(kMaxBoxPixels)) {
    throw core::InputError(subject, std::string("<") + name + "> is missing or not a finite number");
  }
  return v;
}

}  // namespace

BoxAnnotation readVocBoxes(const std::filesystem::path& path, std::string* imageName) {
  const std::string file = path.string();
  const std::string text = readTextFile(path, kMaxAnnotationBytes);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw core::InputError(file, std::string("not XML: ") + (doc.ErrorStr() != nullptr ? doc.ErrorStr() : "?"));
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("annotation");
  if (root == nullptr) {
    throw core::InputError(file, "not a Pascal VOC annotation (no <annotation> element)");
  }
  const tinyxml2::XMLElement* size = root->FirstChildElement("size");
  if (size == nullptr) {
    throw core::InputError(file, "no <size> (the image's width and height)");
  }
  BoxAnnotation out;
  const double width = xmlNumber(size, "width", file + ": <size>");
  const double height = xmlNumber(size, "height", file + ": <size>");
  if (width < 1 || height < 1 || width != std::floor(width) || height != std::floor(height)) {
    throw core::InputError(file, "<size> needs positive whole <width> and <height>");
  }
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  if (imageName != nullptr) {
    const tinyxml2::XMLElement* name = root->FirstChildElement("filename");
    *imageName = name != nullptr && name->GetText() != nullptr ? name->GetText() : "";
  }
  int index = 0;
  for (const tinyxml2::XMLElement* o = root->FirstChildElement("object"); o != nullptr;
       o = o->NextSiblingElement("object")) {
    const std::string subject = file + ": object " + std::to_string(index++);
    const tinyxml2::XMLElement* name = o->FirstChildElement("name");
    const tinyxml2::XMLElement* box = o->FirstChildElement("bndbox");
    if (box == nullptr) {
      throw core::InputError(subject, "no <bndbox>");
    }
    // VOC pixels are 1-based.
    ImageBox b =
        clippedBox(name != nullptr && name->GetText() != nullptr ? name->GetText() : "",
                   xmlNumber(box, "xmin", subject) - 1, xmlNumber(box, "ymin", subject) - 1,
                   xmlNumber(box, "xmax", subject) - 1, xmlNumber(box, "ymax", subject) - 1, out.width, out.height);
    out.boxes.push_back(std::move(b));
  }
  return out;
}

std::vector<CocoImageBoxes> readCocoBoxes(const std::filesystem::path& path) {
  const std::string file = path.string();
  const nlohmann::json j = readJsonFile(path, kMaxAnnotationBytes);
  if (!j.is_object() || !j.contains("images") || !j["images"].is_array() || !j.contains("annotations") ||
      !j["annotations"].is_array()) {
    throw core::InputError(file, "not a COCO file (needs \"images\" and \"annotations\" arrays)");
  }
  std::map<std::int64_t, std::string> categories;
  if (j.contains("categories") && j["categories"].is_array()) {
    for (const auto& c : j["categories"]) {
      if (c.is_object() && c.contains("id") && c["id"].is_number_integer()) {
        categories[c["id"].get<std::int64_t>()] = c.value("name", std::string());
      }
    }
  }
  std::vector<CocoImageBoxes> out;
  std::map<std::int64_t, std::size_t> byId;
  int index = 0;
  for (const auto& im : j["images"]) {
    const std::string subject = file + ": images[" + std::to_string(index++) + "]";
    if (!im.is_object() || !im.contains("id") || !im["id"].is_number_integer() || !im.contains("file_name") ||
        !im["file_name"].is_string() || !im.contains("width") || !im.contains("height")) {
      throw core::InputError(subject, "needs an integer id, a file_name and positive integer width and height");
    }
    // In range before narrowing: get<int>() of 4294967297 would wrap to a width of 1.
    const auto width = static_cast<int>(integerIn(im["width"], 1, kMaxBoxPixels, subject, "width"));
    const auto height = static_cast<int>(integerIn(im["height"], 1, kMaxBoxPixels, subject, "height"));
    if (!byId.emplace(im["id"].get<std::int64_t>(), out.size()).second) {
      throw core::InputError(subject, "its id is used twice");
    }
    CocoImageBoxes entry;
    entry.fileName = im["file_name"].get<std::string>();
    entry.boxes.width = width;
    entry.boxes.height = height;
    out.push_back(std::move(entry));
  }
  index = 0;
  for (const auto& a : j["annotations"]) {
    const std::string subject = file + ": annotations[" + std::to_string(index++) + "]";
    if (!a.is_object() || !a.contains("image_id") || !a["image_id"].is_number_integer() || !a.contains("bbox") ||
        !a["bbox"].is_array() || a["bbox"].size() != 4) {
      throw core::InputError(subject, "needs an integer image_id and a bbox [x, y, width, height]");
    }
    const auto image = byId.find(a["image_id"].get<std::int64_t>());
    if (image == byId.end()) {
      throw core::InputError(subject, "its image_id is not among the images");
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const auto& n = a["bbox"][k];
      if (!n.is_number() || !std::isfinite(n.get<double>()) ||
          std::abs(n.get<double>()) > static_cast<double>(kMaxBoxPixels)) {
        throw core::InputError(subject, "its bbox holds something that is not a finite number");
      }
      v[k] = n.get<double>();
    }
    if (v[2] <= 0 || v[3] <= 0) {
      throw core::InputError(subject, "its bbox has no area");
    }
    std::string label;
    if (a.contains("category_id") && a["category_id"].is_number_integer()) {
      const auto c = categories.find(a["category_id"].get<std::int64_t>());
      if (c == categories.end()) {
        throw core::InputError(subject, "its category_id is not among the categories");
      }
      label = c->second;
    }
    BoxAnnotation& boxes = out[image->second].boxes;
    // COCO boxes are [x, y, w, h] in continuous pixels: the last pixel covered is x + w − 1.
    boxes.boxes.push_back(
        clippedBox(label, v[0], v[1], v[0] + v[2] - 1.0, v[1] + v[3] - 1.0, boxes.width, boxes.height));
  }
  return out;
}

}  // namespace pomeseg::io
