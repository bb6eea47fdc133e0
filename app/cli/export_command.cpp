// pomeseg-cli export: a run's point estimate as SemanticKITTI, labelled PCD / PLY, or apples.json.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/label_sources.h"
#include "engine/annotation/instance_spheres.h"
#include "engine/annotation/run_labels.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace pomeseg::cli {
namespace {

struct ExportOptions {
  std::string run;
  std::string format;
  std::string out;
  std::string classes;
  bool json = false;
};

/// PATH with `extension` (replacing a known one, or appended).
std::filesystem::path withExtension(std::filesystem::path path, const std::string& extension) {
  const std::string e = path.extension().string();
  if (e == ".label" || e == ".bin" || e == ".pcd" || e == ".ply" || e == ".json") {
    path.replace_extension(extension);
  } else {
    path += extension;
  }
  return path;
}

}  // namespace

void addExportCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Export a run's point-estimate labels (SemanticKITTI, PCD, PLY, apples.json)");
  cmd->add_option("--run", o->run, "Run folder (scan or segment --out)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--format", o->format, "semantickitti | pcd | ply | json")
      ->required()
      ->check(CLI::IsMember({"semantickitti", "pcd", "ply", "json"}));
  cmd->add_option("--out", o->out,
                  "Output path; semantickitti writes OUT.label with OUT.bin and OUT.pcd beside it (same point order)")
      ->required();
  cmd->add_option("--classes", o->classes, "Class table JSON (default: the standard table)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &action] {
    action = [o] {
      const core::ClassTable table = classTableOption(o->classes);
      const annotation::RunLabels run = annotation::pointEstimateLabels(o->run, table);
      std::vector<std::filesystem::path> written;
      if (o->format == "semantickitti") {
        written = {withExtension(o->out, ".label"), withExtension(o->out, ".bin"), withExtension(o->out, ".pcd")};
        io::writeSemanticKittiLabels(written[0], run.labels);
        io::writeKittiBin(written[1], run.map);
        io::writeCloud(written[2], run.map, io::CloudEncoding::Binary);
      } else if (o->format == "pcd" || o->format == "ply") {
        written = {withExtension(o->out, "." + o->format)};
        io::writeLabelledCloud(written[0], run.map, run.labels);
      } else {
        written = {withExtension(o->out, ".json")};
        const auto spheres = annotation::fitInstanceSpheres(run.map, run.labels, table);
        io::writeJsonFile(written[0], annotation::applesJsonFromSpheres(spheres, table));
      }
      std::size_t instances = 0;
      {
        std::vector<bool> seen(65536, false);
        for (const auto i : run.labels.instances) {
          instances += i != 0 && !seen[i] ? 1 : 0;
          seen[i] = true;
        }
      }
      if (o->json) {
        nlohmann::json files = nlohmann::json::array();
        for (const auto& w : written) {
          files.push_back(w.string());
        }
        printJsonLine({{"points", run.labels.size()}, {"instances", instances}, {"files", files}});
      } else {
        for (const auto& w : written) {
          std::printf("wrote %s\n", w.string().c_str());
        }
        std::printf("%zu points, %zu instances\n", run.labels.size(), instances);
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
