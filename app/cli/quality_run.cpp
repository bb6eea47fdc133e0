#include "app/cli/quality_run.h"

#include "app/cli/predicted_apples.h"
#include "app/cli/simulated_world.h"
#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/io/data_paths.h"
#include "engine/io/json_file.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/scan/camera_defaults.h"
#include "engine/scan/run_config.h"
#include "engine/scan/scan_segmentation.h"
#include "engine/segmentation/segmentation.h"
#include "engine/sim/camera_simulation.h"
#include "engine/sim/realism.h"
#include "engine/sim/row_simulation.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/visibility.h"
#include "engine/simrig/first_snapshot.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <set>

namespace pomeseg::cli {
namespace {

std::string profileName(const QualityRunOptions& o) {
  return o.cameraProfile.empty() ? "sr300" : o.cameraProfile;
}

/// A row scan's standoff for this seed: uniform in [min, max], the same for every method and run of the seed.
double standoffFor(const QualityRunOptions& o) {
  if (o.selection != "row") {
    return 0.0;
  }
  if (!(o.standoffMin > 0.0) || o.standoffMax < o.standoffMin) {
    throw core::InputError("--standoff", "needs 0 < min ≤ max (m)");
  }
  const double u = static_cast<double>(core::mix64(o.seed ^ 0x57A0DULL) >> 11U) / 9007199254740992.0;
  return o.standoffMin + u * (o.standoffMax - o.standoffMin);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The map of the scene and the true camera poses of its views.
struct ScannedScene {
  perception::PipelineResult map;
  std::vector<core::Pose> cameras;
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::Sr300Simulator> sensor;
  sim::SimulationOptions simulation;
};

/// A fixed-pose scan (the arm's pattern, or a row rig at `standoff` from the canopy with no arm) with the chosen
/// camera, mapped by the pipeline.
ScannedScene scanFixedPoses(const QualityRunOptions& o, const scan::RunConfig& config, double standoff) {
  ScannedScene out;
  sim::SceneSpec spec = sim::loadScene(o.scene, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
  const sim::SimulatedCamera camera = sim::simulatedCamera(core::cameraProfile(profileName(o), "--camera-profile"));
  out.simulation.intrinsics = camera.intrinsics;
  out.simulation.noise = camera.noise;
  sim::turnOffEffects(o.idealEffects, out.simulation, spec);
  out.simulation.views = o.views;
  out.simulation.seed = o.seed;
  out.simulation.fkError.seed = o.seed;
  sim::RowRig rig;
  rig.standoff = standoff;
  const sim::SimulatedSession session = o.selection == "row" ? sim::simulateRowSession(spec, out.simulation, rig)
                                                             : simrig::simulateAimedSession(spec, out.simulation);
  perception::ScanPipeline pipeline(config.pipeline);
  for (const auto& v : session.views) {
    (void)pipeline.addView(sim::frameOf(v, out.simulation.intrinsics));
    out.cameras.push_back(v.truePose);
  }
  out.map = pipeline.finish();
  out.scene = session.scene;
  out.sensor = std::make_shared<const sim::Sr300Simulator>(session.scene, out.simulation.intrinsics,
                                                           out.simulation.noise, out.simulation.light);
  return out;
}

ScannedScene scanScene(const QualityRunOptions& o, const scan::RunConfig& config, double standoff) {
  if (o.selection == "row" || o.selection == "pattern") {
    return scanFixedPoses(o, config, standoff);
  }
  ScannedScene out;
  simrig::RigOptions rig = rigOptions(o.scene, o.seed, 3.0, 0.3);
  rig.idealEffects = o.idealEffects;
  SimulatedWorld world = makeSimulatedWorld(rig);
  scan::ActiveScanOptions options;
  options.views = o.views;
  options.selection = *planning::viewSelectionFromName(o.selection);
  options.sphere.seed = o.seed;
  options.pipeline = config.pipeline;
  options.keepFrames = true;
  scan::ActiveScanResult active = scan::runActiveScan(*world.camera, *world.arm, options);
  for (const auto& f : active.frames) {
    out.cameras.push_back(f.truePose.value_or(core::Pose::Identity()));
  }
  out.map = active.pipeline.finish();
  out.scene = world.scene;
  out.sensor = world.sensor;
  out.simulation = world.simulation;
  return out;
}

MethodScore score(const std::string& method, const ScannedScene& scanned, const scan::RunConfig& config,
                  const std::vector<eval::TrueApple>& truth, const std::set<int>& appleIds) {
  segmentation::SegmentationConfig segmentation = config.segmentation;
  segmentation.method = method;
  segmentation.surfaces = false;  // scoring needs the apples, not their surfaces
  const segmentation::SegmentationResult result = scan::segmentScan(scanned.map, segmentation, std::nullopt);
  MethodScore s;
  s.method = method;
  s.seconds = result.seconds;
  s.detection = eval::evaluateDetections(predictedApples(result), truth);
  if (method == "dp-gpis" && !result.posterior.cluster.empty()) {
    s.parts = eval::partAssociations(scanned.map.map, result.posterior.cluster, result.posterior.entropy, appleIds,
                                     result.posterior.associationProbability);
  }
  return s;
}

}  // namespace

QualityRun runQualityScene(const QualityRunOptions& o) {
  if (o.selection != "row" && o.selection != "pattern" && !o.cameraProfile.empty() && o.cameraProfile != "sr300") {
    throw core::InputError("--camera-profile", "active scans use the SR300 on the arm; use --selection pattern or row");
  }
  const double standoff = standoffFor(o);
  // The processing defaults follow the simulated camera and its working distance (explicit values would win).
  nlohmann::json document = o.configFile.empty() ? nlohmann::json::object() : io::readJsonFile(o.configFile);
  if (!document.is_object()) {
    throw core::InputError(o.configFile, "a configuration must be a JSON object");
  }
  if (!document.contains("camera")) {
    document["camera"] = {{"profile", profileName(o)}, {"working_distance", o.selection == "row" ? standoff : 0.0}};
  }
  scan::RunConfig config = scan::runConfigFromJson(document, o.configFile.empty() ? "--camera-profile" : o.configFile);
  scan::SamplerOverrides overrides;
  overrides.seed = o.seed;
  if (o.sweeps > 0) {
    overrides.sweeps = o.sweeps;
  }
  if (o.chains > 0) {
    overrides.chains = o.chains;
  }
  scan::applyOverrides(config, overrides);

  const auto started = std::chrono::steady_clock::now();
  const ScannedScene scanned = scanScene(o, config, standoff);
  QualityRun run;
  run.scene = sim::sceneLabel(o.scene);
  run.seed = o.seed;
  run.cameraProfile = profileName(o);
  run.standoff = standoff;
  run.scanSeconds = secondsSince(started);
  const std::vector<double> visible =
      sim::appleVisibleFractions(scanned.sensor->caster(), scanned.simulation.intrinsics, scanned.cameras,
                                 scanned.simulation.noise.minRange, scanned.simulation.noise.maxRange);
  std::vector<eval::TrueApple> truth;
  std::set<int> appleIds;
  for (std::size_t i = 0; i < scanned.scene->apples.size(); ++i) {
    const auto& a = scanned.scene->apples[i];
    truth.push_back({a.instanceId, a.centre, a.radius, i < visible.size() ? visible[i] : 0.0});
    appleIds.insert(a.instanceId);
  }
  run.apples = truth.size();
  for (const char* method : {"dp-gpis", "baseline"}) {
    run.methods.push_back(score(method, scanned, config, truth, appleIds));
  }
  return run;
}

}  // namespace pomeseg::cli
