// pomeseg-cli bench views: apples found vs number of views for the next-view rules (farthest, information).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/scene_options.h"
#include "app/cli/stderr_progress.h"
#include "app/cli/view_experiment.h"
#include "engine/sim/scene_spec.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace pomeseg::cli {
namespace {

struct ViewBenchOptions : ViewExperimentOptions {
  bool json = false;
};

int runViewBench(const ViewBenchOptions& o) {
  StderrProgress sink("bench views", !o.json);
  const core::Progress progress(sink, "bench views");
  struct Curve {
    std::vector<double> found, precision;
    std::vector<int> runs;
    std::size_t apples = 0;
  };
  std::map<std::pair<std::string, std::string>, Curve> curves;
  runViewExperiment(o, progress, [&](const ViewExperimentRun& run) {
    Curve& curve = curves[{run.preset, run.selection}];
    curve.found.resize(static_cast<std::size_t>(o.views), 0.0);
    curve.precision.resize(static_cast<std::size_t>(o.views), 0.0);
    curve.runs.resize(static_cast<std::size_t>(o.views), 0);
    curve.apples = run.apples;
    for (std::size_t k = 0; k < run.byViews.size(); ++k) {
      const auto& m = run.byViews[k];
      curve.found[k] += static_cast<double>(m.matchedPredictions);
      curve.precision[k] += m.precision;
      ++curve.runs[k];
      if (o.json) {
        printJsonLine({{"type", "run"},
                       {"preset", run.preset},
                       {"selection", run.selection},
                       {"seed", run.seed},
                       {"views", k + 1},
                       {"apples_found", m.matchedPredictions},
                       {"predictions", m.predictions},
                       {"apples", run.apples},
                       {"precision", m.precision},
                       {"recall_all", m.recall}});
      }
    }
  });
  for (const auto& presetOrFile : o.presets) {
    const std::string preset = sim::sceneLabel(presetOrFile);  // a scene file is named by its stem
    for (const auto& selection : o.selections) {
      const Curve& c = curves[{preset, selection}];
      if (o.json) {
        nlohmann::json mean = nlohmann::json::array();
        for (std::size_t k = 0; k < c.found.size(); ++k) {
          mean.push_back(c.runs[k] > 0 ? c.found[k] / c.runs[k] : 0.0);
        }
        printJsonLine({{"type", "summary"},
                       {"preset", preset},
                       {"selection", selection},
                       {"seeds", o.seeds},
                       {"apples", c.apples},
                       {"mean_apples_found_by_views", mean}});
      } else {
        std::printf("%-13s %-12s apples found (of %zu) after 1..%d views:", preset.c_str(), selection.c_str(), c.apples,
                    o.views);
        for (std::size_t k = 0; k < c.found.size(); ++k) {
          std::printf(" %5.1f", c.runs[k] > 0 ? c.found[k] / c.runs[k] : 0.0);
        }
        std::printf("   (precision at %d: %.2f)\n", o.views,
                    !c.runs.empty() && c.runs.back() > 0 ? c.precision.back() / c.runs.back() : 0.0);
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
  CLI::Option* presets = cmd->add_option("--presets", o->presets, "Scene presets")->capture_default_str();
  addScenesOption(*cmd, o->scenes);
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
  cmd->callback([o, presets, &action] {
    o->presets = scenesToRun(o->presets, *presets, o->scenes);
    action = [o] { return runViewBench(*o); };
  });
}

}  // namespace pomeseg::cli
