#include "engine/annotation/label_export.h"

#include "engine/annotation/instance_spheres.h"
#include "engine/io/cloud_writer.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <algorithm>

namespace pomeseg::annotation {

const std::vector<LabelFormatInfo>& labelFormats() {
  static const std::vector<LabelFormatInfo> formats{
      {LabelFormat::Pcd, "pcd", "Labelled PCD", ".pcd", true},
      {LabelFormat::Ply, "ply", "Labelled PLY", ".ply", true},
      {LabelFormat::SemanticKitti, "semantickitti", "SemanticKITTI", ".label", true},
      {LabelFormat::ApplesJson, "json", "Apples", ".json", false},
  };
  return formats;
}

std::optional<LabelFormat> labelFormatFromName(const std::string& name) {
  const auto& all = labelFormats();
  const auto it = std::find_if(all.begin(), all.end(), [&](const LabelFormatInfo& f) { return name == f.name; });
  return it == all.end() ? std::nullopt : std::optional(it->format);
}

std::optional<LabelFormat> labelFormatOfPath(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const auto& all = labelFormats();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const LabelFormatInfo& f) { return extension == f.extension; });
  return it == all.end() ? std::nullopt : std::optional(it->format);
}

std::filesystem::path withLabelExtension(std::filesystem::path path, LabelFormat format) {
  const auto& all = labelFormats();
  const auto info = std::find_if(all.begin(), all.end(), [&](const LabelFormatInfo& f) { return f.format == format; });
  if (labelFormatOfPath(path) || path.extension() == ".bin") {
    path.replace_extension(info->extension);
  } else {
    path += info->extension;
  }
  return path;
}

std::vector<std::filesystem::path> writeLabels(const std::filesystem::path& path, LabelFormat format,
                                               const core::PointCloud& cloud, const core::PointLabels& labels,
                                               const core::ClassTable& table, const LabelWriteOptions& options) {
  const std::filesystem::path main = withLabelExtension(path, format);
  std::vector<std::filesystem::path> written{main};
  switch (format) {
    case LabelFormat::SemanticKitti: {
      io::writeSemanticKittiLabels(main, labels);
      written.push_back(std::filesystem::path(main).replace_extension(".bin"));
      io::writeKittiBin(written.back(), cloud);
      if (options.cloudBeside) {
        written.push_back(std::filesystem::path(main).replace_extension(".pcd"));
        io::writeCloud(written.back(), cloud, io::CloudEncoding::Binary);
      }
      break;
    }
    case LabelFormat::Pcd:
    case LabelFormat::Ply:
      io::writeLabelledCloud(main, cloud, labels);
      break;
    case LabelFormat::ApplesJson:
      io::writeJsonFile(main, applesJsonFromSpheres(fitInstanceSpheres(cloud, labels, table), table));
      break;
  }
  return written;
}

}  // namespace pomeseg::annotation
