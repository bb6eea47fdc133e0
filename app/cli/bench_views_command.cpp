// pomeseg-cli bench views: apples found vs number of views for the next-view rules (farthest, information).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/simulated_world.h"
#include "app/cli/stderr_progress.h"
#include "engine/eval/detection_metrics.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/segmentation/segmentation.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace pomeseg::cli {
namespace {

struct ViewBenchOptions {
  std::vector<std::string> presets{"trellis-demo"};
  std::vector<std::string> selections{"farthest", "information"};
  int views = 6;
  int seeds = 3;
  int sweeps = 60;
  bool json = false;
};

/// Apples correctly located (matched to a true apple) after the first k views, k = 1..views.
std::vector<eval::DetectionMetrics> applesPerViewCount(const scan::ActiveScanResult& active, const sim::Scene& scene,
                                                       const ViewBenchOptions& o, std::uint64_t seed) {
  std::vector<eval::TrueApple> truth;
  for (const auto& a : scene.apples) {
    truth.push_back({a.instanceId, a.center, a.radius, 1.0});  // every apple counts: coverage is the point
  }
  segmentation::SegmentationConfig config;
  config.sampler.sweeps = o.sweeps;
  config.sampler.burnIn = o.sweeps / 3;
  config.sampler.seed = seed;
  config.surfaces = false;
  std::vector<eval::DetectionMetrics> out;
  for (std::size_t k = 1; k <= active.frames.size(); ++k) {
    perception::ScanPipeline pipeline(active.pipeline.config());
    for (std::size_t i = 0; i < k; ++i) {
      (void)pipeline.addView(active.frames[i]);
    }
    const perception::PipelineResult r = pipeline.finish();
    const segmentation::SensorViewpoints viewpoints = scan::sensorViewpoints(r);
    const segmentation::SegmentationResult seg = segmentation::segmentParts(r.parts, r.map, viewpoints, config);
    std::vector<eval::PredictedApple> predicted;
    for (const auto& a : seg.apples) {
      predicted.push_back({a.id, a.centre, a.radius, a.probability});
    }
    out.push_back(eval::evaluateDetections(predicted, truth, 0.0));
  }
  return out;
}

int runViewBench(const ViewBenchOptions& o) {
  StderrProgress sink("bench views", !o.json);
  const core::Progress progress(sink, "bench views");
  const std::size_t jobs = o.presets.size() * o.selections.size() * static_cast<std::size_t>(o.seeds);
  std::size_t job = 0;
  for (const auto& preset : o.presets) {
    for (const auto& selection : o.selections) {
      std::vector<double> found(static_cast<std::size_t>(o.views), 0.0);
      std::vector<double> precision(static_cast<std::size_t>(o.views), 0.0);
      std::vector<int> runs(static_cast<std::size_t>(o.views), 0);
      std::size_t truths = 0;
      for (int seed = 1; seed <= o.seeds; ++seed) {
        progress.report(static_cast<double>(job++) / jobs, preset + " " + selection + " seed " + std::to_string(seed));
        SimulatedWorld world = makeSimulatedWorld(preset, static_cast<std::uint64_t>(seed), 3.0, 0.3);
        scan::ActiveScanOptions options;
        options.views = o.views;
        options.selection = *planning::viewSelectionFromName(selection);
        options.sphere.seed = static_cast<std::uint64_t>(seed);
        options.keepFrames = true;
        const scan::ActiveScanResult active = scan::runActiveScan(*world.camera, *world.arm, options);
        const auto metrics = applesPerViewCount(active, *world.scene, o, static_cast<std::uint64_t>(seed));
        truths = world.scene->apples.size();
        for (std::size_t k = 0; k < metrics.size(); ++k) {
          found[k] += static_cast<double>(metrics[k].matchedPredictions);
          precision[k] += metrics[k].precision;
          ++runs[k];
          if (o.json) {
            printJsonLine({{"type", "run"},
                           {"preset", preset},
                           {"selection", selection},
                           {"seed", seed},
                           {"views", k + 1},
                           {"apples_found", metrics[k].matchedPredictions},
                           {"predictions", metrics[k].predictions},
                           {"apples", truths},
                           {"precision", metrics[k].precision},
                           {"recall_all", metrics[k].recall}});
          }
        }
      }
      if (o.json) {
        nlohmann::json mean = nlohmann::json::array();
        for (std::size_t k = 0; k < found.size(); ++k) {
          mean.push_back(runs[k] > 0 ? found[k] / runs[k] : 0.0);
        }
        printJsonLine({{"type", "summary"},
                       {"preset", preset},
                       {"selection", selection},
                       {"seeds", o.seeds},
                       {"apples", truths},
                       {"mean_apples_found_by_views", mean}});
      } else {
        std::printf("%-13s %-12s apples found (of %zu) after 1..%d views:", preset.c_str(), selection.c_str(), truths,
                    o.views);
        for (std::size_t k = 0; k < found.size(); ++k) {
          std::printf(" %5.1f", runs[k] > 0 ? found[k] / runs[k] : 0.0);
        }
        std::printf("   (precision at %d: %.2f)\n", o.views, runs.back() > 0 ? precision.back() / runs.back() : 0.0);
      }
    }
  }
  return 0;
}

}  // namespace

void addBenchViewsCommand(CLI::App& bench, CommandAction& action) {
  auto o = std::make_shared<ViewBenchOptions>();
  CLI::App* cmd =
      bench.add_subcommand("views", "Apples found vs number of views for each next-view rule (active scans)");
  cmd->add_option("--presets", o->presets, "Scene presets")->capture_default_str();
  cmd->add_option("--selections", o->selections, "Next-view rules")
      ->capture_default_str()
      ->check(CLI::IsMember({"farthest", "information"}));
  cmd->add_option("--views", o->views, "Views per scan")->capture_default_str()->check(CLI::Range(1, 20));
  cmd->add_option("--seeds", o->seeds, "Scenes (seeds 1..N) per preset and rule")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cmd->add_option("--sweeps", o->sweeps, "Gibbs sweeps of each segmentation")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  cmd->add_flag("--json", o->json, "One JSON object per result line");
  cmd->callback([o, &action] { action = [o] { return runViewBench(*o); }; });
}

}  // namespace pomeseg::cli
