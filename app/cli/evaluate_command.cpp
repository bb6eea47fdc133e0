// pomeseg-cli evaluate: apples against simulated (or annotated) ground truth.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/core/error.h"
#include "engine/eval/detection_metrics.h"
#include "engine/eval/part_metrics.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace pomeseg::cli {
namespace {

struct EvaluateOptions {
  std::string pred;
  std::string gt;
  double minVisible = 0.25;
  double matchFraction = 0.5;
  double minProbability = 0.0;
  bool json = false;
};

}  // namespace

void addEvaluateCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd =
      app.add_subcommand("evaluate", "Precision, recall, F1 and errors of apples.json against scene_gt.json");
  cmd->add_option("--pred", o->pred, "Predicted apples (RUN/apples.json)")->required();
  cmd->add_option("--gt", o->gt, "Ground truth (SESSION/scene_gt.json)")->required();
  cmd->add_option("--min-visible", o->minVisible, "Recall counts apples at least this visible")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--match-fraction", o->matchFraction, "A match: centres within this fraction of the true radius")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--min-probability", o->minProbability, "Ignore predictions less probable than this")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &action] {
    action = [o] {
      std::vector<eval::PredictedApple> predicted;
      for (const auto& p : eval::readApples(o->pred)) {
        if (p.probability >= o->minProbability) {
          predicted.push_back(p);
        }
      }
      const auto truth = eval::readTrueApples(o->gt);
      const eval::DetectionMetrics m = eval::evaluateDetections(predicted, truth, o->minVisible, o->matchFraction);
      const auto run = std::filesystem::path(o->pred).parent_path();
      std::optional<eval::PartAssociationMetrics> parts;
      if (std::filesystem::exists(run / "segmentation.json") && std::filesystem::exists(run / "map.pcd")) {
        parts = eval::evaluatePartAssociations(run, o->gt);
      }
      if (o->json) {
        nlohmann::json j = {{"predictions", m.predictions},
                            {"truths", m.truths},
                            {"visible_truths", m.visibleTruths},
                            {"matched", m.matchedPredictions},
                            {"precision", m.precision},
                            {"recall", m.recall},
                            {"f1", m.f1},
                            {"median_center_error_mm", m.medianCentreError * 1000},
                            {"median_radius_error_mm", m.medianRadiusError * 1000}};
        if (parts) {
          j["parts"] = parts->parts;
          j["wrong_parts"] = parts->wrong;
          j["entropy_auroc"] = std::isfinite(parts->auroc) ? nlohmann::json(parts->auroc) : nlohmann::json(nullptr);
          j["mean_entropy_wrong"] = parts->meanEntropyWrong;
          j["mean_entropy_correct"] = parts->meanEntropyCorrect;
        }
        printJsonLine(j);
      } else {
        std::printf("precision %.3f, recall %.3f, F1 %.3f (%zu predictions, %zu of %zu visible apples found)\n",
                    m.precision, m.recall, m.f1, m.predictions, m.matchedVisible, m.visibleTruths);
        std::printf("median centre error %.2f mm, median radius error %.2f mm\n", m.medianCentreError * 1000,
                    m.medianRadiusError * 1000);
        if (parts) {
          std::printf(
              "parts: %zu, wrongly associated %zu; entropy AUROC %.3f (mean entropy %.3f wrong vs %.3f correct)\n",
              parts->parts, parts->wrong, parts->auroc, parts->meanEntropyWrong, parts->meanEntropyCorrect);
        }
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
