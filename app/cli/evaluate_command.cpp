// pomeseg-cli evaluate: apples against simulated (or annotated) ground truth.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/detection_json.h"
#include "app/cli/label_sources.h"
#include "engine/annotation/run_labels.h"
#include "engine/core/error.h"
#include "engine/eval/detection_metrics.h"
#include "engine/eval/label_metrics.h"
#include "engine/eval/label_report.h"
#include "engine/eval/part_metrics.h"
#include "engine/eval/plot.h"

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
  std::string predLabels;
  std::string gtLabels;
  std::string classes;
  std::string report;
  double minVisible = 0.25;
  double matchFraction = 0.5;
  double minProbability = 0.0;
  bool json = false;
};

nlohmann::json labelMetricsJson(const eval::LabelMetrics& m) {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& c : m.classes) {
    classes[c.name] = number(c.iou);
  }
  nlohmann::json reliability = nlohmann::json::array();
  for (const auto& b : m.reliability) {
    reliability.push_back({{"low", b.low}, {"high", b.high}, {"points", b.points}, {"error_rate", b.errorRate}});
  }
  nlohmann::json j{{"points", m.points},
                   {"ignored", m.ignored},
                   {"class_iou", classes},
                   {"mean_iou", m.meanIoU},
                   {"accuracy", m.accuracy},
                   {"instances_true", m.instancesTrue},
                   {"instances_predicted", m.instancesPredicted},
                   {"instances_matched", m.instancesMatched},
                   {"pq", m.panopticQuality},
                   {"sq", m.segmentationQuality},
                   {"rq", m.recognitionQuality},
                   {"matched_instance_iou", m.matchedInstanceIoU},
                   {"ari", m.adjustedRandIndex}};
  if (m.hasEntropy) {
    j["entropy_auroc_points"] = number(m.entropyAuroc);
    j["wrong_points"] = m.wrongPoints;
    j["reliability"] = reliability;
  }
  return j;
}

void printLabelMetrics(const eval::LabelMetrics& m) {
  std::printf("labels: %zu points; mean IoU %.3f, accuracy %.3f;", m.points, m.meanIoU, m.accuracy);
  for (const auto& c : m.classes) {
    if (std::isfinite(c.iou)) {
      std::printf(" %s %.3f", c.name.c_str(), c.iou);
    }
  }
  std::printf("\ninstances: %zu true, %zu predicted, %zu matched; PQ %.3f (SQ %.3f, RQ %.3f), ARI %.3f\n",
              m.instancesTrue, m.instancesPredicted, m.instancesMatched, m.panopticQuality, m.segmentationQuality,
              m.recognitionQuality, m.adjustedRandIndex);
  if (m.hasEntropy) {
    std::printf("entropy: AUROC %.3f over points (%zu wrong of %zu)\n", m.entropyAuroc, m.wrongPoints, m.points);
  }
}

}  // namespace

void addEvaluateCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd =
      app.add_subcommand("evaluate", "Precision, recall, F1 and errors of apples.json against scene_gt.json");
  cmd->add_option("--pred", o->pred, "Predicted apples (RUN/apples.json)");
  cmd->add_option("--gt", o->gt, "Ground truth (SESSION/scene_gt.json)");
  cmd->add_option("--pred-labels", o->predLabels,
                  "Predicted per-point labels: a run folder (its point estimate), a labelled .pcd/.ply, or a .label");
  cmd->add_option(
      "--gt-labels", o->gtLabels,
      "Ground-truth labels (.pcd/.ply/.label, e.g. annotated); default with a run and --gt: the simulated truth");
  cmd->add_option("--classes", o->classes, "Class table JSON (default: the standard table)");
  cmd->add_option("--report", o->report, "Write DIR/report.md with PNG plots of the label metrics");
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
      if (!o->gt.empty()) {
        // A recorded session (a real camera, a .bag) has no scene_gt.json: say so rather than "no such file".
        const std::filesystem::path gt(o->gt);
        const std::filesystem::path folder = std::filesystem::is_directory(gt) ? gt : gt.parent_path();
        if (!std::filesystem::is_regular_file(gt) && std::filesystem::is_regular_file(folder / "session.json")) {
          throw core::InputError(o->gt,
                                 "this session has no ground truth: only simulated sessions have a "
                                 "scene_gt.json; label the scan in the GUI and compare with --gt-labels");
        }
      }
      const core::ClassTable table = classTableOption(o->classes);
      if (!o->predLabels.empty()) {
        // Label metrics alone: predicted against annotated or simulated labels of the same cloud.
        // A .label has no size of its own: the other side gives it.
        const bool predIsBare = std::filesystem::path(o->predLabels).extension() == ".label";
        core::PointLabels truth;
        core::PointLabels predicted;
        if (!o->gtLabels.empty()) {
          if (predIsBare) {
            truth = loadLabels(o->gtLabels, table);
            predicted = loadLabels(o->predLabels, table, truth.size());
          } else {
            predicted = loadLabels(o->predLabels, table);
            truth = loadLabels(o->gtLabels, table, predicted.size());
          }
        } else if (!o->gt.empty() && std::filesystem::is_directory(o->predLabels)) {
          predicted = loadLabels(o->predLabels, table);
          auto simulated = annotation::simulatedGroundTruth(o->predLabels, o->gt, table);
          if (!simulated) {
            throw core::InputError(o->predLabels, "the run's map has no ground-truth 'label' field: give --gt-labels");
          }
          truth = std::move(*simulated);
        } else {
          throw core::InputError("--gt-labels", "needed with --pred-labels (or --gt with a run folder)");
        }
        const eval::LabelMetrics m = eval::evaluateLabels(predicted, truth, table);
        if (!o->report.empty()) {
          eval::writeLabelReport(o->report, m, "pomeseg label evaluation",
                                 {"prediction: " + o->predLabels,
                                  "ground truth: " + (o->gtLabels.empty() ? o->gt + " (simulated)" : o->gtLabels)});
        }
        if (o->json) {
          printJsonLine({{"labels", labelMetricsJson(m)}});
        } else {
          printLabelMetrics(m);
        }
        return 0;
      }
      if (o->pred.empty() || o->gt.empty()) {
        throw core::InputError("evaluate", "give --pred RUN/apples.json and --gt scene_gt.json, or --pred-labels");
      }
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
      std::optional<eval::LabelMetrics> labels;
      if (std::filesystem::exists(run / "segmentation.json") && std::filesystem::exists(run / "map.pcd")) {
        parts = eval::evaluatePartAssociations(run, o->gt);
        if (const auto trueLabels = annotation::simulatedGroundTruth(run, o->gt, table)) {
          labels = eval::evaluateLabels(annotation::pointEstimateLabels(run, table).labels, *trueLabels, table);
          if (!o->report.empty()) {
            eval::writeLabelReport(o->report, *labels, "pomeseg evaluation of " + run.string(),
                                   {"prediction: the point estimate of " + run.string(), "ground truth: " + o->gt}, &m,
                                   parts ? &*parts : nullptr);
          }
        }
      }
      if (!o->report.empty() && !labels) {
        throw core::InputError("--report",
                               "the run has no per-point ground truth to report on: give --pred-labels "
                               "and --gt-labels");
      }
      if (o->json) {
        nlohmann::json j = detectionJson(m);
        j["truths"] = m.truths;
        j["visible_truths"] = m.visibleTruths;
        j["matched"] = m.matchedPredictions;
        j["min_visible"] = o->minVisible;
        if (parts) {
          j["parts"] = parts->parts;
          j["wrong_parts"] = parts->wrong;
          j["entropy_auroc"] = std::isfinite(parts->auroc) ? nlohmann::json(parts->auroc) : nlohmann::json(nullptr);
          j["mean_entropy_wrong"] = parts->meanEntropyWrong;
          j["mean_entropy_correct"] = parts->meanEntropyCorrect;
          j["ece"] = std::isfinite(parts->ece) ? nlohmann::json(parts->ece) : nlohmann::json(nullptr);
        }
        if (labels) {
          j["labels"] = labelMetricsJson(*labels);
        }
        printJsonLine(j);
      } else {
        std::printf("precision %.3f, recall %.3f, F1 %.3f (%zu predictions, %zu of %zu visible apples found)\n",
                    m.precision, m.recall, m.f1, m.predictions, m.matchedVisible, m.visibleTruths);
        std::printf("median centre error %.2f mm, median radius error %.2f mm; diameter MAE %s mm, bias %s mm\n",
                    m.medianCentreError * 1000, m.medianRadiusError * 1000,
                    eval::formatFixed(m.diameterMae * 1000, 2).c_str(),
                    eval::formatFixed(m.diameterBias * 1000, 2).c_str());
        std::printf("every apple: recall %.3f, F1 %.3f (%zu of %zu found)\n", m.recallAll, m.f1All,
                    m.matchedPredictions, m.truths);
        if (m.intervalMatches > 0) {
          std::printf(
              "credible intervals over %zu matched apples: true radius in the 90 %% / 50 %% interval %.1f / "
              "%.1f %%, true centre coordinates %.1f / %.1f %%\n",
              m.intervalMatches, 100 * m.radiusCoverage90, 100 * m.radiusCoverage50, 100 * m.centreCoverage90,
              100 * m.centreCoverage50);
        }
        for (const auto& bin : m.bins) {
          std::printf("  %3.0f-%3.0f %% visible: %zu of %zu found (recall %s, F1 %s), median errors %s / %s mm\n",
                      bin.low * 100, bin.high * 100, bin.matched, bin.truths, eval::formatFixed(bin.recall).c_str(),
                      eval::formatFixed(bin.f1).c_str(), eval::formatFixed(bin.medianCentreError * 1000, 1).c_str(),
                      eval::formatFixed(bin.medianRadiusError * 1000, 1).c_str());
        }
        if (parts) {
          std::printf(
              "parts: %zu, wrongly associated %zu; entropy AUROC %.3f (mean entropy %.3f wrong vs %.3f correct)\n",
              parts->parts, parts->wrong, parts->auroc, parts->meanEntropyWrong, parts->meanEntropyCorrect);
          if (std::isfinite(parts->ece)) {
            std::printf(
                "association probabilities: expected calibration error %.3f; reliability (stated -> right, "
                "parts):%s\n",
                parts->ece, calibrationBinsText(parts->reliability).c_str());
          }
        }
        if (labels) {
          printLabelMetrics(*labels);
        }
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
