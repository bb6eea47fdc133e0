// pomeseg-cli transfer-labels: the labels of one scan proposed for another scan of the same trellis.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/label_sources.h"
#include "engine/annotation/label_transfer.h"
#include "engine/annotation/run_labels.h"
#include "engine/core/error.h"
#include "engine/io/label_files.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

namespace pomeseg::cli {
namespace {

struct TransferOptions {
  std::string from;
  std::string labels;
  std::string to;
  std::string out;
  std::string initial;
  std::string classes;
  double radius = 0.008;
  bool json = false;
};

}  // namespace

void addTransferLabelsCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<TransferOptions>();
  CLI::App* cmd = app.add_subcommand(
      "transfer-labels",
      "Propose the labels of one scan for another of the same trellis (ICP from a rough alignment, labels of the "
      "aligned neighbours, their entropy to review by)");
  cmd->add_option("--from", o->from, "The labelled run folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--labels", o->labels,
                  "Its labels (a labelled PCD / PLY or .label in map.pcd's order; default: its point estimate)");
  cmd->add_option("--to", o->to, "The run folder to label")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Labelled cloud to write: the --to map with the proposed labels (.pcd or .ply)")
      ->required();
  cmd->add_option("--initial", o->initial,
                  "The labelled map's pose in the other's frame to start from, \"tx ty tz qx qy qz qw\" (default: "
                  "identity — both scans in the arm's base frame)");
  cmd->add_option("--radius", o->radius, "m: a point takes the labels of the labelled points this near")
      ->check(CLI::Range(0.001, 0.1))
      ->capture_default_str();
  cmd->add_option("--classes", o->classes, "Class table JSON (default: the standard table)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &action] {
    action = [o] {
      const auto start = std::chrono::steady_clock::now();
      const core::ClassTable table = classTableOption(o->classes);
      annotation::RunLabels from = annotation::pointEstimateLabels(o->from, table);
      if (!o->labels.empty()) {
        from.labels = loadLabels(o->labels, table, from.map.size());
        if (from.labels.size() != from.map.size()) {
          throw core::InputError(o->labels, "has " + std::to_string(from.labels.size()) + " labels for the " +
                                                std::to_string(from.map.size()) + " points of " + o->from);
        }
      }
      const annotation::RunLabels to = annotation::pointEstimateLabels(o->to, table);
      annotation::LabelTransferOptions options;
      options.radius = o->radius;
      if (!o->initial.empty()) {
        const auto pose = core::parseTum(o->initial);
        if (!pose) {
          throw core::InputError("--initial", "must be \"tx ty tz qx qy qz qw\", got \"" + o->initial + "\"");
        }
        options.initial = *pose;
      }
      const annotation::LabelTransfer t = annotation::transferLabels(from.map, from.labels, to.map, options);
      io::writeLabelledCloud(o->out, to.map, t.suggestions);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const auto tum = core::toTum(t.alignment);
      if (o->json) {
        printJsonLine({{"out", o->out},
                       {"points", to.map.size()},
                       {"labelled", t.labelled},
                       {"aligned", t.aligned},
                       {"decision", t.decision},
                       {"alignment", tum},
                       {"rms_residual_mm", 1000.0 * t.rmsResidual},
                       {"inlier_ratio", t.inlierRatio},
                       {"seconds", seconds}});
      } else {
        if (!t.aligned) {
          printWarning("ICP did not refine the alignment (" + t.decision + "): the initial one was used");
        }
        std::printf("wrote %s: %zu of %zu points labelled; alignment %.4f %.4f %.4f (m), ICP %s, %.2f mm RMS\n",
                    o->out.c_str(), t.labelled, to.map.size(), tum[0], tum[1], tum[2], t.decision.c_str(),
                    1000.0 * t.rmsResidual);
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
