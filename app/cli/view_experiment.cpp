#include "app/cli/view_experiment.h"

#include "app/cli/predicted_apples.h"
#include "app/cli/simulated_world.h"
#include "engine//planning/viewpoint_planner.h"
#include "engine/segmentation/segmentation.h"
#include "engine/sim/scene_spec.h"

namespace pomeseg::cli {
namespace {

/// Apples correctly located (matched to a true apple) after the first k views, k = 1..views.
std::vector<eval::DetectionMetrics> applesPerViewCount(const scan::ActiveScanResult& active, const sim::Scene& scene,
                                                       int sweeps, std::uint64_t seed) {
  std::vector<eval::TrueApple> truth;
  for (const auto& a : scene.apples) {
    truth.push_back({a.instanceId, a.centre, a.radius, 1.0});  // every apple counts: coverage is the point
  }
  segmentation::SegmentationConfig config;
  config.sampler.sweeps = sweeps;
  config.sampler.burnIn = sweeps / 3;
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
    out.push_back(eval::evaluateDetections(predictedApples(seg), truth, 0.0));
  }
  return out;
}

}  // namespace

void runViewExperiment(const ViewExperimentOptions& o, const core::Progress& progress,
                       const std::function<void(const ViewExperimentRun&)>& onRun) {
  const std::size_t jobs = o.presets.size() * o.selections.size() * static_cast<std::size_t>(o.seeds);
  std::size_t job = 0;
  for (const auto& preset : o.presets) {
    for (const auto& selection : o.selections) {
      for (int seed = 1; seed <= o.seeds; ++seed) {
        progress.report(static_cast<double>(job++) / static_cast<double>(jobs),
                        preset + " " + selection + " seed " + std::to_string(seed));
        SimulatedWorld world = makeSimulatedWorld(preset, static_cast<std::uint64_t>(seed), 3.0, 0.3);
        scan::ActiveScanOptions options;
        options.views = o.views;
        options.selection = *planning::viewSelectionFromName(selection);
        options.sphere.seed = static_cast<std::uint64_t>(seed);
        options.keepFrames = true;
        const scan::ActiveScanResult active = scan::runActiveScan(*world.camera, *world.arm, options);
        ViewExperimentRun run;
        run.preset = sim::sceneLabel(preset);
        run.selection = selection;
        run.seed = seed;
        run.apples = world.scene->apples.size();
        run.byViews = applesPerViewCount(active, *world.scene, o.sweeps, static_cast<std::uint64_t>(seed));
        onRun(run);
      }
    }
  }
  progress.report(1.0, "done");
}

}  // namespace pomeseg::cli
