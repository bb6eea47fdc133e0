#include "engine/perception/run_output.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/cloud_writer.h"
#include "engine/io/json_file.h"

#include <fstream>

namespace pomeseg::perception {
namespace {

void writeJson(const std::filesystem::path& path, const nlohmann::json& j) {
  io::writeJsonFile(path, j);
}

}  // namespace

nlohmann::json segmentationJson(const PartSet& set) {
  nlohmann::json parts = nlohmann::json::array();
  for (const Part& p : set.parts) {
    parts.push_back({{"id", p.id},
                     {"centroid", {p.centroid.x(), p.centroid.y(), p.centroid.z()}},
                     {"normal", {p.normal.x(), p.normal.y(), p.normal.z()}},
                     {"color", {p.meanColor.r, p.meanColor.g, p.meanColor.b}},
                     {"n_points", p.points.size()},
                     {"n_voxels", p.voxels.size()}});
  }
  nlohmann::json adjacency = nlohmann::json::array();
  for (const auto& [a, b] : set.adjacency) {
    adjacency.push_back({a, b});
  }
  return {{"format", "pomeseg-segmentation"},
          {"version", 1},
          {"frame", "base"},
          {"units", "m"},
          {"supervoxels",
           {{"voxel_resolution", set.options.voxelResolution}, {"seed_resolution", set.options.seedResolution}}},
          {"parts", parts},
          {"adjacency", adjacency},
          {"method", nullptr},
          {"objects", nlohmann::json::array()},
          {"samples", nullptr}};
}

void writeRunFolder(const std::filesystem::path& directory, const PipelineResult& result, const nlohmann::json& input) {
  io::requireCreatable(directory);
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw core::InputError(directory.string(),
                           "cannot create the run folder: " + (ec ? ec.message() : std::string("not a folder")));
  }
  io::writeCloud(directory / "map.pcd", result.map);
  io::writeCloud(directory / "map_full.pcd", result.mapFull);
  writeJson(directory / "segmentation.json", segmentationJson(result.parts));
  nlohmann::json report = result.report();
  report["input"] = input;
  writeJson(directory / "report.json", report);
}

}  // namespace pomeseg::perception
