// pomeseg-cli experiment fig4 | fig5: the paper's experiments on simulated scenes, as CSV and PNG plots.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/predicted_apples.h"
#include "app/cli/scene_options.h"
#include "app/cli/simulated_world.h"
#include "app/cli/stderr_progress.h"
#include "app/cli/view_experiment.h"
#include "engine//core/error.h"
#include "engine/eval/detection_metrics.h"
#include "engine/eval/plot.h"
#include "engine/io/atomic_file.h"
#include "engine/perception/supervoxels.h"
#include "engine/segmentation/segmentation.h"
#include "engine/sim/scene_spec.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

namespace pomeseg::cli {
namespace {

struct Fig4Options : ViewExperimentOptions {
  std::string out;
  bool json = false;
};

struct Fig5Options {
  std::string out;
  std::string preset = "trellis-demo";
  std::uint64_t seed = 1;
  int views = 5;
  std::vector<double> voxels{0.003, 0.004, 0.006, 0.008};
  std::vector<double> seedSizes{0.015, 0.02, 0.025, 0.035};
  int sweeps = 30;
  bool json = false;
};

std::filesystem::path outputFolder(const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    throw core::InputError(out, "cannot create the output folder" + (ec ? ": " + ec.message() : ""));
  }
  return out;
}

int runFig4(const Fig4Options& o) {
  const std::filesystem::path dir = outputFolder(o.out);
  StderrProgress sink("experiment fig4", !o.json);
  const core::Progress progress(sink, "experiment fig4");
  std::ostringstream csv;
  csv << "preset,selection,seed,views,apples_found,apples,predictions,precision\n";
  std::map<std::pair<std::string, std::string>, std::vector<std::vector<double>>> found;  // per views: per seed
  std::map<std::string, std::size_t> apples;
  runViewExperiment(o, progress, [&](const ViewExperimentRun& run) {
    auto& curve = found[{run.preset, run.selection}];
    curve.resize(run.byViews.size());
    apples[run.preset] = run.apples;
    for (std::size_t k = 0; k < run.byViews.size(); ++k) {
      const auto& m = run.byViews[k];
      curve[k].push_back(static_cast<double>(m.matchedPredictions));
      csv << run.preset << ',' << run.selection << ',' << run.seed << ',' << k + 1 << ',' << m.matchedPredictions << ','
          << run.apples << ',' << m.predictions << ',' << m.precision << '\n';
    }
  });
  io::writeTextFile(dir / "fig4.csv", csv.str());
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& presetOrFile : o.presets) {
    const std::string preset = sim::sceneLabel(presetOrFile);  // a scene file is named by its stem
    std::vector<eval::PlotSeries> series;
    for (const auto& selection : o.selections) {
      eval::PlotSeries s;
      s.name = selection;
      nlohmann::json mean = nlohmann::json::array();
      const auto& curve = found[{preset, selection}];
      for (std::size_t k = 0; k < curve.size(); ++k) {
        double sum = 0.0;
        for (const double v : curve[k]) {
          sum += v;
        }
        const double m = curve[k].empty() ? 0.0 : sum / static_cast<double>(curve[k].size());
        s.x.push_back(static_cast<double>(k + 1));
        s.y.push_back(m);
        mean.push_back(m);
      }
      series.push_back(s);
      summary.push_back(
          {{"preset", preset}, {"selection", selection}, {"apples", apples[preset]}, {"mean_found", mean}});
      if (!o.json) {
        std::printf("%-13s %-12s apples found (of %zu) after 1..%d views:", preset.c_str(), selection.c_str(),
                    apples[preset], o.views);
        for (const double v : s.y) {
          std::printf(" %5.1f", v);
        }
        std::printf("\n");
      }
    }
    eval::writeLineChart(dir / ("fig4_" + preset + ".png"), series,
                         "Apples correctly located, " + preset + " (" + std::to_string(apples[preset]) + " apples, " +
                             std::to_string(o.seeds) + " seeds)",
                         "viewpoints", "apples found");
  }
  if (o.json) {
    printJsonLine({{"experiment", "fig4"}, {"out", dir.string()}, {"curves", summary}});
  } else {
    std::printf("wrote %s/fig4.csv and fig4_<preset>.png\n", dir.string().c_str());
  }
  return 0;
}

int runFig5(const Fig5Options& o) {
  const std::filesystem::path dir = outputFolder(o.out);
  StderrProgress sink("experiment fig5", !o.json);
  const core::Progress progress(sink, "experiment fig5");
  progress.report(0.0, "scanning " + o.preset);
  SimulatedWorld world = makeSimulatedWorld(o.preset, o.seed, 3.0, 0.3);
  scan::ActiveScanOptions scanOptions;
  scanOptions.views = o.views;
  scanOptions.sphere.seed = o.seed;
  scan::ActiveScanResult active = scan::runActiveScan(*world.camera, *world.arm, scanOptions);
  const perception::PipelineResult map = active.pipeline.finish();
  const segmentation::SensorViewpoints viewpoints = scan::sensorViewpoints(map);
  std::vector<eval::TrueApple> truth;
  for (const auto& a : world.scene->apples) {
    truth.push_back({a.instanceId, a.centre, a.radius, 1.0});
  }
  std::ostringstream csv;
  csv << "voxel_resolution_m,seed_resolution_m,parts,supervoxel_ms,ms_per_sample,apples_found,apples,f1\n";
  std::map<double, eval::PlotSeries> partsBySeed;
  std::map<double, eval::PlotSeries> timeBySeed;
  const std::size_t cells = o.voxels.size() * o.seedSizes.size();
  std::size_t cell = 0;
  for (const double seedSize : o.seedSizes) {
    for (const double voxel : o.voxels) {
      progress.report(0.1 + 0.9 * static_cast<double>(cell++) / static_cast<double>(cells),
                      "voxel " + std::to_string(voxel * 1000).substr(0, 4) + " mm, seed " +
                          std::to_string(seedSize * 1000).substr(0, 4) + " mm");
      if (seedSize <= voxel) {
        continue;
      }
      perception::SupervoxelOptions svo = active.pipeline.config().supervoxels;
      svo.voxelResolution = voxel;
      svo.seedResolution = seedSize;
      const auto svStart = std::chrono::steady_clock::now();
      const perception::PartSet parts = perception::extractSupervoxels(map.map, svo);
      const double svMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - svStart).count();
      segmentation::SegmentationConfig config;
      config.sampler.chains = 1;
      config.sampler.sweeps = o.sweeps;
      config.sampler.burnIn = o.sweeps / 3;
      config.sampler.seed = o.seed;
      config.surfaces = false;
      // Time per Gibbs sample (one sweep over every part): from the first to the last sample.
      std::chrono::steady_clock::time_point first{};
      std::chrono::steady_clock::time_point last{};
      int samples = 0;
      const segmentation::SampleSink timing = [&](const segmentation::Sample&) {
        last = std::chrono::steady_clock::now();
        if (samples++ == 0) {
          first = last;
        }
      };
      const segmentation::SegmentationResult seg =
          segmentation::segmentParts(parts, map.map, viewpoints, config, {}, {}, timing);
      const double msPerSample =
          samples > 1 ? std::chrono::duration<double, std::milli>(last - first).count() / (samples - 1) : 0.0;
      const eval::DetectionMetrics m = eval::evaluateDetections(predictedApples(seg), truth, 0.0);
      csv << voxel << ',' << seedSize << ',' << parts.parts.size() << ',' << svMs << ',' << msPerSample << ','
          << m.matchedPredictions << ',' << truth.size() << ',' << m.f1 << '\n';
      const std::string name = "seed " + eval::formatFixed(seedSize * 1000, 0) + " mm";
      partsBySeed[seedSize].name = name;
      partsBySeed[seedSize].x.push_back(voxel * 1000);
      partsBySeed[seedSize].y.push_back(static_cast<double>(parts.parts.size()));
      timeBySeed[seedSize].name = name;
      timeBySeed[seedSize].x.push_back(voxel * 1000);
      timeBySeed[seedSize].y.push_back(msPerSample);
      if (o.json) {
        printJsonLine({{"type", "cell"},
                       {"voxel_resolution_m", voxel},
                       {"seed_resolution_m", seedSize},
                       {"parts", parts.parts.size()},
                       {"ms_per_sample", msPerSample},
                       {"apples_found", m.matchedPredictions},
                       {"f1", m.f1}});
      } else {
        std::printf(
            "voxel %4.1f mm, seed %4.1f mm: %5zu parts, %7.2f ms per Gibbs sample, %zu of %zu apples (F1 %.2f)\n",
            voxel * 1000, seedSize * 1000, parts.parts.size(), msPerSample, m.matchedPredictions, truth.size(), m.f1);
      }
    }
  }
  io::writeTextFile(dir / "fig5.csv", csv.str());
  const auto values = [](const std::map<double, eval::PlotSeries>& m) {
    std::vector<eval::PlotSeries> v;
    for (const auto& [k, s] : m) {
      v.push_back(s);
    }
    return v;
  };
  eval::writeLineChart(dir / "fig5_parts.png", values(partsBySeed), "Parts over voxel resolution, per seed size",
                       "voxel resolution (mm)", "parts");
  eval::writeLineChart(dir / "fig5_time.png", values(timeBySeed), "Time per Gibbs sample", "voxel resolution (mm)",
                       "ms per sample");
  if (!o.json) {
    std::printf("wrote %s/fig5.csv, fig5_parts.png and fig5_time.png (map of %zu points)\n", dir.string().c_str(),
                map.map.size());
  }
  return 0;
}

}  // namespace

void addExperimentCommand(CLI::App& app, CommandAction& action) {
  CLI::App* experiment = app.add_subcommand("experiment", "The paper's experiments on simulated scenes (CSV + PNG)");
  experiment->require_subcommand(1);

  auto f4 = std::make_shared<Fig4Options>();
  f4->presets = {"trellis-demo", "trellis-dense"};
  f4->views = 8;
  f4->seeds = 3;
  CLI::App* fig4 = experiment->add_subcommand("fig4", "Apples correctly located vs number of viewpoints, both rules");
  fig4->add_option("--out", f4->out, "Output folder")->required();
  CLI::Option* presets = fig4->add_option("--presets", f4->presets, "Scene presets")->capture_default_str();
  addScenesOption(*fig4, f4->scenes);
  fig4->add_option("--selections", f4->selections, "Next-view rules")
      ->capture_default_str()
      ->check(CLI::IsMember({"farthest", "information"}));
  fig4->add_option("--views", f4->views, "Viewpoints per scan")->capture_default_str()->check(CLI::Range(1, 20));
  fig4->add_option("--seeds", f4->seeds, "Scenes (seeds 1..N) per preset")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  fig4->add_option("--sweeps", f4->sweeps, "Gibbs sweeps per segmentation")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  fig4->add_flag("--json", f4->json, "One JSON summary line");
  fig4->callback([f4, presets, &action] {
    f4->presets = scenesToRun(f4->presets, *presets, f4->scenes);
    action = [f4] { return runFig4(*f4); };
  });

  auto f5 = std::make_shared<Fig5Options>();
  CLI::App* fig5 =
      experiment->add_subcommand("fig5", "Parts and time per Gibbs sample over voxel resolution x seed size");
  fig5->add_option("--out", f5->out, "Output folder")->required();
  addSceneOption(*fig5, fig5->add_option("--preset", f5->preset, "Scene preset")->capture_default_str(), f5->preset);
  fig5->add_option("--seed", f5->seed, "Scene seed")->capture_default_str();
  fig5->add_option("--views", f5->views, "Views of the scan")->capture_default_str()->check(CLI::Range(1, 20));
  fig5->add_option("--voxel-resolutions", f5->voxels, "m")->capture_default_str()->check(CLI::Range(0.001, 0.05));
  fig5->add_option("--seed-resolutions", f5->seedSizes, "m")->capture_default_str()->check(CLI::Range(0.002, 0.2));
  fig5->add_option("--sweeps", f5->sweeps, "Gibbs sweeps per cell")->capture_default_str()->check(CLI::Range(5, 10000));
  fig5->add_flag("--json", f5->json, "One JSON object per cell");
  fig5->callback([f5, &action] { action = [f5] { return runFig5(*f5); }; });
}

}  // namespace pomeseg::cli
