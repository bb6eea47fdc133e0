// pomeseg-cli info FILE: points, fields and bounds of a PCD/PLY file.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/io/cloud_reader.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace pomeseg::cli {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  std::uint64_t maxPoints = io::ReadLimits{}.maxPoints;
};

std::string typeName(const io::FieldInfo& f) {
  std::string name = std::string(1, f.type) + std::to_string(f.size);
  if (f.count != 1) {
    name += "x" + std::to_string(f.count);
  }
  return name;
}

nlohmann::json toJson(const io::LoadedCloud& loaded) {
  const auto& info = loaded.info;
  const auto bounds = loaded.cloud.bounds();
  nlohmann::json fields = nlohmann::json::array();
  for (const auto& f : info.fields) {
    fields.push_back({{"name", f.name}, {"type", std::string(1, f.type)}, {"size", f.size}, {"count", f.count}});
  }
  return {{"file", info.path.string()},
          {"format", io::formatName(info.format)},
          {"encoding", info.encoding},
          {"points", info.points},
          {"width", info.width},
          {"height", info.height},
          {"organized", info.height > 1},
          {"finite_points", info.points - loaded.nonFinitePoints},
          {"non_finite_points", loaded.nonFinitePoints},
          {"has_color", loaded.cloud.hasColors()},
          {"fields", fields},
          {"bounds",
           {{"min", {bounds.min.x(), bounds.min.y(), bounds.min.z()}},
            {"max", {bounds.max.x(), bounds.max.y(), bounds.max.z()}}}},
          {"file_size", info.fileSize},
          {"warnings", loaded.warnings}};
}

void printHuman(const io::LoadedCloud& loaded) {
  const auto& info = loaded.info;
  const auto b = loaded.cloud.bounds();
  const auto e = b.extent();
  std::cout << "file:      " << info.path.string() << '\n'
            << "format:    " << io::formatName(info.format) << " (" << info.encoding << ")\n"
            << "points:    " << info.points;
  if (info.height > 1) {
    std::cout << " (organised " << info.width << " x " << info.height << ")";
  }
  std::cout << '\n' << "finite:    " << info.points - loaded.nonFinitePoints;
  if (loaded.nonFinitePoints > 0) {
    std::cout << " (" << loaded.nonFinitePoints << " NaN or infinite)";
  }
  std::cout << '\n' << "fields:   ";
  for (const auto& f : info.fields) {
    std::cout << ' ' << f.name << ':' << typeName(f);
  }
  std::cout << '\n' << "colour:    " << (loaded.cloud.hasColors() ? "rgb" : "none") << '\n';
  // Streamed, not printed into a fixed buffer: a float's largest value has 39 digits before the point.
  std::ostringstream text;
  text << std::fixed << std::setprecision(4) << "bounds:    x [" << b.min.x() << ", " << b.max.x() << "]  y ["
       << b.min.y() << ", " << b.max.y() << "]  z [" << b.min.z() << ", " << b.max.z() << "] m\n"
       << "extent:    " << e.x() << " x " << e.y() << " x " << e.z() << " m\n";
  std::cout << text.str();
}

}  // namespace

void addInfoCommand(CLI::App& app, CommandAction& action) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print points, fields and bounds of a PCD or PLY file");
  cmd->add_option("FILE", options->file, "Point cloud file (.pcd or .ply)")->required();
  cmd->add_flag("--json", options->json, "Print one JSON object on stdout");
  cmd->add_option("--max-points", options->maxPoints, "Refuse files declaring more points than this")
      ->capture_default_str();
  cmd->callback([options, &action] {
    action = [options] {
      io::CloudReadOptions readOptions;
      readOptions.limits.maxPoints = options->maxPoints;
      readOptions.keepNonFinite = true;  // info reports them; nothing is dropped
      const io::LoadedCloud loaded = io::readCloud(options->file, readOptions);
      if (options->json) {
        printJsonLine(toJson(loaded));
      } else {
        printHuman(loaded);
        for (const auto& w : loaded.warnings) {
          printWarning(options->file + ": " + w);
        }
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
