#include "engine/io/box_annotations.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::io {
namespace {

int pixelOf(const nlohmann::json& v, const std::string& subject) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) ||
      std::abs(v.get<double>()) > static_cast<double>(kMaxBoxPixels)) {
    throw core::InputError(subject, "a corner coordinate is not a finite number");
  }
  return static_cast<int>(std::lround(v.get<double>()));
}

}  // namespace

BoxAnnotation readSuperviselyBoxes(const std::filesystem::path& path) {
  const nlohmann::json j = readJsonFile(path);
  const std::string file = path.string();
  if (!j.is_object() || !j.contains("size") || !j["size"].is_object()) {
    throw core::InputError(file, "not a Supervisely annotation (no \"size\" object)");
  }
  BoxAnnotation out;
  const auto& size = j["size"];
  if (!size.contains("width") || !size.contains("height")) {
    throw core::InputError(file, "\"size\" needs positive integer \"width\" and \"height\"");
  }
  // In range before narrowing: get<int>() of 4294967297 would wrap to a width of 1.
  out.width = static_cast<int>(integerIn(size["width"], 1, kMaxBoxPixels, file + ": \"size\"", "width"));
  out.height = static_cast<int>(integerIn(size["height"], 1, kMaxBoxPixels, file + ": \"size\"", "height"));
  if (!j.contains("objects")) {
    return out;
  }
  if (!j["objects"].is_array()) {
    throw core::InputError(file, "\"objects\" is not an array");
  }
  int index = 0;
  for (const auto& o : j["objects"]) {
    const std::string subject = file + ": object " + std::to_string(index++);
    if (!o.is_object()) {
      throw core::InputError(subject, "not an object");
    }
    if (o.value("geometryType", std::string()) != "rectangle") {
      continue;
    }
    const auto points = o.find("points");
    if (points == o.end() || !points->is_object() || !points->contains("exterior") ||
        !(*points)["exterior"].is_array() || (*points)["exterior"].size() != 2) {
      throw core::InputError(subject, "a rectangle needs points.exterior with two corners");
    }
    const auto& corners = (*points)["exterior"];
    for (const auto& c : corners) {
      if (!c.is_array() || c.size() != 2) {
        throw core::InputError(subject, "a corner is not [x, y]");
      }
    }
    ImageBox box;
    box.label = o.value("classTitle", std::string());
    if (o.contains("description") && o["description"].is_string()) {
      box.description = o["description"].get<std::string>();
    }
    const int ax = pixelOf(corners[0][0], subject);
    const int ay = pixelOf(corners[0][1], subject);
    const int bx = pixelOf(corners[1][0], subject);
    const int by = pixelOf(corners[1][1], subject);
    box.x0 = std::clamp(std::min(ax, bx), 0, out.width - 1);
    box.x1 = std::clamp(std::max(ax, bx), 0, out.width - 1);
    box.y0 = std::clamp(std::min(ay, by), 0, out.height - 1);
    box.y1 = std::clamp(std::max(ay, by), 0, out.height - 1);
    out.boxes.push_back(std::move(box));
  }
  return out;
}

}  // namespace pomeseg::io
