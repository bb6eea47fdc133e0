// pomeseg-cli export: a run's point estimate as SemanticKITTI, labelled PCD / PLY, or apples.json; or its labels
// propagated to every view of its session as 2D training data (COCO, VOC, YOLO, mask PNGs).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/label_sources.h"
#include "engine/annotation/label_export.h"
#include "engine/annotation/run_labels.h"
#include "engine/annotation/run_views.h"
#include "engine/annotation/training_export.h"
#include "engine/core/error.h"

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
  std::string session;
  std::string labels;
  bool json = false;
};

/// The formats' names, as --format takes them: the 3D label formats, then the 2D training-data ones.
std::vector<std::string> formatNames() {
  std::vector<std::string> names;
  for (const auto& f : annotation::labelFormats()) {
    names.emplace_back(f.name);
  }
  for (const auto& n : annotation::trainingFormatNames()) {
    names.push_back(n);
  }
  return names;
}

/// The run's labels (or --labels') propagated to every view of its session, written as training data.
int exportTrainingData(const ExportOptions& o, annotation::TrainingFormat format, const core::ClassTable& table) {
  std::optional<core::PointLabels> labels;
  if (!o.labels.empty()) {
    labels = loadLabels(o.labels, table, annotation::pointEstimateLabels(o.run, table).map.size());
  }
  const annotation::TrainingExport done =
      annotation::exportRunTrainingData(o.run, o.session, labels, format, o.out, table);
  if (o.json) {
    printJsonLine({{"views", done.views},
                   {"instances_in_views", done.instanceViews},
                   {"files", done.files.size()},
                   {"session", done.session.string()},
                   {"seconds", done.seconds}});
  } else {
    std::printf("wrote %zu file(s) to %s: %zu views of %s, %zu instance views, in %.2f s\n", done.files.size(),
                o.out.c_str(), done.views, done.session.string().c_str(), done.instanceViews, done.seconds);
  }
  return 0;
}

}  // namespace

void addExportCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd =
      app.add_subcommand("export", "Export a run's point-estimate labels (SemanticKITTI, PCD, PLY, apples.json)");
  cmd->add_option("--run", o->run, "Run folder (scan or segment --out)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option(
         "--format", o->format,
         "semantickitti | pcd | ply | json (the 3D labels), or coco | voc | yolo | masks (the labels propagated "
         "to every view of the run's session: 2D training data with visible and amodal masks)")
      ->required()
      ->check(CLI::IsMember(formatNames()));
  cmd->add_option(
         "--out", o->out,
         "Output path; semantickitti writes OUT.label with OUT.bin and OUT.pcd beside it (same point order); the 2D "
         "formats write a folder")
      ->required();
  cmd->add_option("--classes", o->classes, "Class table JSON (default: the standard table)");
  cmd->add_option("--session", o->session,
                  "2D formats: the session the run was made from (default: the one its report.json names)");
  cmd->add_option("--labels", o->labels,
                  "2D formats: labels of the run's map to propagate instead of its point estimate (a labelled PCD / "
                  "PLY or a .label from the annotation tool, in map.pcd's point order)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &action] {
    action = [o] {
      const core::ClassTable table = classTableOption(o->classes);
      if (const auto training = annotation::trainingFormatFromName(o->format)) {
        return exportTrainingData(*o, *training, table);
      }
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
