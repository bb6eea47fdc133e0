// pomeseg-cli export: a run's point estimate as SemanticKITTI, labelled PCD / PLY, or apples.json.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/label_sources.h"
#include "engine/annotation/label_export.h"
#include "engine/annotation/run_labels.h"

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

/// The formats' names, as --format takes them.
std::vector<std::string> formatNames() {
  std::vector<std::string> names;
  for (const auto& f : annotation::labelFormats()) {
    names.emplace_back(f.name);
  }
  return names;
}

}  // namespace

void addExportCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd =
      app.add_subcommand("export", "Export a run's point-estimate labels (SemanticKITTI, PCD, PLY, apples.json)");
  cmd->add_option("--run", o->run, "Run folder (scan or segment --out)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--format", o->format, "semantickitti | pcd | ply | json")
      ->required()
      ->check(CLI::IsMember(formatNames()));
  cmd->add_option("--out", o->out,
                  "Output path; semantickitti writes OUT.label with OUT.bin and OUT.pcd beside it (same point order)")
      ->required();
  cmd->add_option("--classes", o->classes, "Class table JSON (default: the standard table)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &action] {
    action = [o] {
      const core::ClassTable table = classTableOption(o->classes);
      const annotation::RunLabels run = annotation::pointEstimateLabels(o->run, table);
      // A run's SemanticKITTI export carries its map beside the labels (the same point order).
      const std::vector<std::filesystem::path> written = annotation::writeLabels(
          o->out, *annotation::labelFormatFromName(o->format), run.map, run.labels, table, {.cloudBeside = true});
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
