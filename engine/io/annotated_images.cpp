// findAnnotatedImages (box_annotations.h): which annotation file belongs to which image, in the layouts annotation
// tools export (Supervisely, Pascal VOC, COCO).
#include "engine/core/error.h"
#include "engine/io/box_annotations.h"
#include "engine/io/image_io.h"
#include "engine/io/json_file.h"

#include <algorithm>

namespace pomeseg::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kImageExtensions[] = {".png", ".jpg", ".jpeg", ".PNG", ".JPG", ".JPEG"};

fs::path existing(const fs::path& p) {
  return fs::is_regular_file(p) ? p : fs::path();
}

/// X.ext beside `stem` for the first image extension that exists.
fs::path imageBeside(const fs::path& stem) {
  for (const char* ext : kImageExtensions) {
    if (auto p = existing(fs::path(stem).concat(ext)); !p.empty()) {
      return p;
    }
  }
  return {};
}

/// Supervisely: X.json beside X.png, or X.png.json beside X.png or in ../img/ (Supervisely's project layout).
fs::path superviselyImage(const fs::path& json) {
  const fs::path stem = json.parent_path() / json.stem();
  if (stem.has_extension()) {
    if (auto p = existing(stem); !p.empty()) {
      return p;
    }
    if (auto p = existing(json.parent_path().parent_path() / "img" / stem.filename()); !p.empty()) {
      return p;
    }
  }
  return imageBeside(stem);
}

/// VOC: <filename> (or X.png|jpg) beside the XML, or in ../JPEGImages/.
fs::path vocImage(const fs::path& xml, const std::string& named) {
  const fs::path here = xml.parent_path();
  const fs::path images = here.parent_path() / "JPEGImages";
  if (!named.empty()) {
    for (const fs::path& dir : {here, images}) {
      if (auto p = existing(dir / named); !p.empty()) {
        return p;
      }
    }
  }
  if (auto p = imageBeside(here / xml.stem()); !p.empty()) {
    return p;
  }
  return imageBeside(images / xml.stem());
}

enum class Kind { None, Supervisely, Coco };

/// Whether a JSON file is an annotation, judged by its top-level keys; other JSON files are not errors, but a file
/// that does not parse is taken for a broken Supervisely annotation when an image of its name is beside it (so that
/// reading it reports the fault).
Kind jsonKind(const fs::path& path) {
  nlohmann::json j;
  try {
    j = readJsonFile(path, 256U << 20U);
  } catch (const core::InputError&) {
    return superviselyImage(path).empty() ? Kind::None : Kind::Supervisely;
  }
  if (!j.is_object()) {
    return Kind::None;
  }
  if (j.contains("images") && j.contains("annotations")) {
    return Kind::Coco;
  }
  if (j.contains("size") || j.contains("objects")) {
    return Kind::Supervisely;
  }
  return Kind::None;
}

void addFile(const fs::path& file, std::vector<AnnotatedImage>& out, std::vector<std::string>* skipped) {
  const auto skip = [&](const std::string& why) {
    if (skipped != nullptr) {
      skipped->push_back(file.string() + ": " + why);
    }
  };
  const std::string ext = file.extension().string();
  if (ext == ".xml") {
    std::string named;
    BoxAnnotation boxes = readVocBoxes(file, &named);
    const fs::path image = vocImage(file, named);
    if (image.empty()) {
      skip("its image (" + (named.empty() ? file.stem().string() : named) + ") is not there");
      return;
    }
    out.push_back({image, file, std::move(boxes)});
  } else if (ext == ".json") {
    switch (jsonKind(file)) {
      case Kind::Supervisely: {
        const fs::path image = superviselyImage(file);
        if (image.empty()) {
          skip("no image X.png / X.jpg beside it");
          return;
        }
        out.push_back({image, file, readSuperviselyBoxes(file)});
        break;
      }
      case Kind::Coco:
        for (auto& entry : readCocoBoxes(file)) {
          fs::path image = existing(file.parent_path() / entry.fileName);
          if (image.empty()) {
            image = existing(file.parent_path() / "images" / entry.fileName);
          }
          if (image.empty()) {
            skip("image " + entry.fileName + " is not there");
            continue;
          }
          out.push_back({image, file, std::move(entry.boxes)});
        }
        break;
      case Kind::None:
        break;
    }
  }
}

}  // namespace

core::ImageRgb8 readAnnotatedImage(const AnnotatedImage& annotated) {
  core::ImageRgb8 image = readColorImage(annotated.image);
  const BoxAnnotation& boxes = annotated.boxes;
  if (image.width != boxes.width || image.height != boxes.height) {
    throw core::InputError(annotated.annotation.string(), "its size (" + std::to_string(boxes.width) + "x" +
                                                              std::to_string(boxes.height) + ") is not the image's (" +
                                                              std::to_string(image.width) + "x" +
                                                              std::to_string(image.height) + ")");
  }
  return image;
}

std::vector<AnnotatedImage> findAnnotatedImages(const fs::path& path, std::vector<std::string>* skipped) {
  std::vector<AnnotatedImage> out;
  if (fs::is_regular_file(path)) {
    addFile(path, out, skipped);
  } else if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(path, fs::directory_options::skip_permission_denied)) {
      if (entry.is_regular_file() && (entry.path().extension() == ".json" || entry.path().extension() == ".xml")) {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      addFile(f, out, skipped);
    }
  } else {
    throw core::InputError(path.string(), "no such file or folder");
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.image < b.image; });
  return out;
}

}  // namespace pomeseg::io
