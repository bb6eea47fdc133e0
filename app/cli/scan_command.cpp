// pomeseg-cli scan / segment: the perception pipeline over a session (or a simulated scan), or one cloud.
#include "app/cli/bag_session.h"
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/realism_option.h"
#include "app/cli/scene_options.h"
#include "app/cli/simulated_world.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/camera_profile.h"
#include "engine/core/error.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/motion_service.h"
#include "engine/devices/session_camera.h"
#include "engine/io/atomic_file.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/data_paths.h"
#include "engine/io/json_file.h"
#include "engine/perception/run_output.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/planning/planner.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/mount_file.h"
#include "engine/scan/active_scan.h"
#include "engine/scan/camera_defaults.h"
#include "engine/scan/run_config.h"
#include "engine/scan/scan_segmentation.h"
#include "engine/segmentation/segmentation.h"
#include "engine/session/session_reader.h"
#include "engine/session/session_writer.h"
#include "engine/sim/session_simulation.h"
#include "engine/sim/trellis_generator.h"
#include "engine/sim/visibility.h"
#include "engine/simrig/first_snapshot.h"
#include "engine/simrig/planning_scene_builder.h"
#include "engine/simrig/simulated_camera.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

namespace pomeseg::cli {
namespace {

struct ScanOptions {
  std::string preset;
  std::string session;
  std::string cloud;
  int views = 5;
  std::uint64_t seed = 1;
  std::string out;
  std::string config;
  std::string saveSession;
  double fkErrorMm = 3.0;
  double fkErrorDeg = 0.3;
  std::string ideal;
  std::string method;
  std::vector<double> viewpoint;
  std::string selection = "farthest";
  bool streamPosterior = false;
  std::string planner = "ranked+rrt";
  std::string armd;
  std::string tokenFile;
  int sweeps = 0;
  int chains = 0;
  bool json = false;
  bool quiet = false;
  std::string camera = "sim";
  RosCameraCliOptions rosCamera;
  std::string mountFile;         ///< "" = the nominal mount
  std::string cameraProfile;     ///< "" = the config's (or the SR300 defaults)
  double workingDistance = 0.0;  ///< m; 0 = the cloud's median range (segment) or the profile's typical range
};

/// The config file (perception sections plus a "segmentation" object), then the command line's overrides.
/// `sessionProfile`: the camera profile the session's intrinsics state, used when neither the command line nor the
/// document names a camera.
scan::RunConfig loadConfig(const ScanOptions& o, double measuredDistance = 0.0,
                           const std::string& sessionProfile = {}) {
  nlohmann::json document = o.config.empty() ? nlohmann::json::object() : io::readJsonFile(o.config);
  if (!document.is_object()) {
    throw core::InputError(o.config, "a configuration must be a JSON object");
  }
  if (!o.cameraProfile.empty()) {  // the command line's camera replaces the document's
    const double distance = o.workingDistance > 0.0 ? o.workingDistance : measuredDistance;
    document["camera"] = {{"profile", o.cameraProfile}, {"working_distance", distance}};
  } else if (!sessionProfile.empty() && !document.contains("camera")) {
    document["camera"] = {{"profile", sessionProfile}, {"working_distance", 0.0}};
  }
  scan::RunConfig c = scan::runConfigFromJson(document, o.config.empty() ? "--camera-profile" : o.config);
  scan::SamplerOverrides overrides;
  if (!o.method.empty()) {
    overrides.method = o.method;
  }
  if (o.sweeps > 0) {
    overrides.sweeps = o.sweeps;
  }
  if (o.chains > 0) {
    overrides.chains = o.chains;
  }
  overrides.seed = o.seed;
  scan::applyOverrides(c, overrides);
  return c;
}

/// The median distance of a cloud's points from `viewpoint`, clamped to the profile's range: the working distance the
/// camera defaults follow when none is given.
double medianRange(const core::PointCloud& cloud, const Eigen::Vector3d& viewpoint, const std::string& profile) {
  std::vector<double> d;
  d.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    if (p.allFinite()) {
      d.push_back((p.cast<double>() - viewpoint).norm());
    }
  }
  if (d.empty() || profile.empty()) {
    return 0.0;
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const core::CameraProfile p = core::cameraProfile(profile, "--camera-profile");
  return std::clamp(d[d.size() / 2], p.minRange, p.maxRange);
}

void addSegmentationOptions(CLI::App* cmd, ScanOptions& o) {
  cmd->add_option("--camera-profile", o.cameraProfile,
                  "The camera the data comes from: its range and noise set the processing defaults (voxels, "
                  "supervoxel seeds, σ_n, registration distances, range limits); explicit --config values still win")
      ->check(CLI::IsMember(core::cameraProfileNames()));
  cmd->add_option("--working-distance", o.workingDistance,
                  "m from the camera to the canopy for the camera defaults (default: the cloud's median range for "
                  "segment, the profile's typical range for scan)")
      ->check(CLI::Range(0.05, 10.0));
  cmd->add_option("--method", o.method, "dp-gpis (the paper's sampler, default) or baseline (Nguyen et al.)")
      ->check(CLI::IsMember({"dp-gpis", "baseline"}));
  cmd->add_option("--sweeps", o.sweeps, "Gibbs sweeps per chain (overrides the config)")->check(CLI::Range(1, 100000));
  cmd->add_option("--chains", o.chains, "Gibbs chains (overrides the config)")->check(CLI::Range(1, 64));
}

/// Runs segmentation on the pipeline's parts and writes apples.json, segmentation.json, surfaces/.
segmentation::SegmentationResult segmentAndWrite(const ScanOptions& o, const scan::RunConfig& c,
                                                 const perception::PipelineResult& r,
                                                 const segmentation::SensorViewpoints& viewpoints,
                                                 const core::Progress& progress) {
  segmentation::SegmentationResult seg = segmentation::segmentParts(
      r.parts, r.map, viewpoints, c.segmentation, progress, {}, {}, r.mapFull.empty() ? nullptr : &r.mapFull);
  segmentation::writeSegmentation(o.out, seg, perception::segmentationJson(r.parts));
  return seg;
}

void printSummary(const ScanOptions& o, const perception::PipelineResult& r,
                  const segmentation::SegmentationResult& seg) {
  const auto& s = r.summary;
  if (o.json) {
    nlohmann::json report = r.report();
    printJsonLine(
        {{"out", o.out},
         {"method", seg.method},
         {"apples", seg.apples.size()},
         {"segmentation_seconds", seg.seconds},
         {"segmentation_continued", seg.continued},
         {"free_space_ms", 1000.0 * seg.freeSpaceSeconds},
         {"new_fruit_table_ms", 1000.0 * seg.run.newFruitSeconds},
         {"sampling_s", seg.run.seconds},
         {"seconds_per_sweep", seg.run.secondsPerSweep},
         {"fruit_births_accepted", seg.run.fruitMoves.birthsAccepted},
         {"fruit_deaths_accepted", seg.run.fruitMoves.deathsAccepted},
         {"views_used", s.views},
         {"registration_accepted", s.accepted},
         {"map_points", r.mapFull.size()},
         {"filtered_points", r.map.size()},
         {"parts", r.parts.parts.size()},
         {"median_error_final_mm", report["registration_summary"]["median_error_final"]["translation_mm"]},
         {"median_error_aligned_mm", report["registration_summary"]["median_error_aligned"]["translation_mm"]},
         {"per_view_ms", report["timings_ms"]["per_view_median"]},
         {"supervoxels_ms", r.supervoxelMs},
         {"warnings", r.warnings}});
    return;
  }
  std::cout << seg.apples.size() << " apples (" << seg.method << ", " << seg.seconds << " s)";
  if (seg.method == "dp-gpis" && seg.run.sweepsDone > 0) {
    std::cout << ": " << seg.run.sweepsDone << " sweeps x " << seg.config.sampler.chains << " chains, "
              << seg.run.secondsPerSweep * 1000 << " ms per sweep";
  }
  std::cout << '\n';
  for (const auto& w : seg.warnings) {
    printWarning(w);
  }
  std::cout << "wrote " << o.out << ": " << r.mapFull.size() << " map points (" << r.map.size()
            << " after the colour filter), " << r.parts.parts.size() << " parts; " << s.views << " views, "
            << s.accepted << " refined by ICP";
  if (s.evaluated > 0) {
    std::cout << "; median pose error " << s.medianPrior.translation * 1000 << " mm -> "
              << s.medianFinal.translation * 1000 << " mm (aligned " << s.medianAligned.translation * 1000 << " mm, "
              << s.medianAligned.rotation * 180 / std::numbers::pi << " deg)";
  }
  std::cout << '\n';
  for (const auto& w : r.warnings) {
    printWarning(w);
  }
}

/// The --mount file, or the nominal mount.
robot::MountRecord mountOf(const ScanOptions& o) {
  return o.mountFile.empty() ? robot::MountRecord{} : robot::readMountFile(o.mountFile);
}

/// A recorded frame's camera pose with another mount: forward kinematics of its joints. Throws core::InputError for a
/// frame without joints (its pose cannot be re-derived).
core::Pose cameraPoseWith(const core::RgbdFrame& frame, const robot::CameraMount& mount) {
  if (!frame.joints) {
    throw core::InputError("--mount", "frame " + std::to_string(frame.index) +
                                          " of the session has no joints: its camera pose cannot be re-derived with "
                                          "another mount (drop --mount to use the recorded poses)");
  }
  return robot::cameraPose(robot::SawyerModel{}, robot::jointsFromArray(*frame.joints), mount);
}

/// A simulated scan driven by the arm: next-view selection, planning and execution, in process
/// or through pomeseg-armd. Returns the run's "input" record; `posterior` gets the scan's last interim posterior (the
/// final segmentation continues it).
nlohmann::json activeScan(const ScanOptions& o, const segmentation::SegmentationConfig& segmentation,
                          perception::ScanPipeline& pipeline, const core::Progress& progress,
                          std::optional<segmentation::SegmentationResult>& posterior) {
  const std::string name = o.preset.empty() ? "trellis-demo" : o.preset;
  simrig::RigOptions rig = rigOptions(name, o.seed, o.fkErrorMm, o.fkErrorDeg);
  rig.armd = o.armd;
  rig.token = o.tokenFile.empty() ? std::string() : devices::readTokenFile(o.tokenFile);
  rig.idealEffects = idealEffects(o.ideal);
  const robot::MountRecord mount = mountOf(o);
  rig.mount = mount.mount;
  SimulatedWorld world = makeSimulatedWorld(rig);
  const sim::SceneSpec& spec = world.spec;
  const sim::SimulationOptions& simulation = world.simulation;
  const auto& scene = world.scene;
  const auto& sensor = world.sensor;
  devices::ArmController& controller = *world.arm;
  scan::ActiveScanOptions options;
  options.views = o.views;
  options.selection = *planning::viewSelectionFromName(o.selection);
  options.planner = o.planner;
  options.sphere.seed = o.seed;
  options.pipeline = pipeline.config();
  options.keepFrames = !o.saveSession.empty();
  options.mount = mount.mount;
  options.interim = scan::interimConfig(segmentation);
  options.streamPosterior = o.streamPosterior;
  std::unique_ptr<devices::CameraSource> rosCamera;
  if (o.camera == "ros") {
    RosCameraCliOptions ros = o.rosCamera;
    ros.mount = mount.mount;
    rosCamera = makeRosCamera(ros);  // a real (or ROS-simulated) camera on the arm
  }
  scan::ActiveScanResult active =
      scan::runActiveScan(rosCamera ? *rosCamera : *world.camera, controller, options, progress);
  pipeline = std::move(active.pipeline);
  posterior = std::move(active.posterior);
  nlohmann::json moves = nlohmann::json::array();
  for (const auto& v : active.views) {
    if (v.index == 0) {
      continue;
    }
    moves.push_back({{"view", v.index},
                     {"planner", v.move.planner},
                     {"plan_ms", v.move.planMs},
                     {"trajectory_s", v.move.trajectoryDuration},
                     {"attempts", v.attempts},
                     {"candidates", v.candidates},
                     {"reachable", v.reachable},
                     {"selection_ms", v.selectionMs},
                     {"posterior_ms", v.posteriorMs},
                     {"posterior_continued", v.posteriorContinued}});
  }
  for (const auto& w : active.warnings) {
    printWarning(w);
  }
  if (!o.saveSession.empty() && rosCamera) {
    // A real camera: the frames as recorded, with the arm's joints and reported poses, and no ground truth (there
    // is none: the preset's apples and "true" poses would be fabricated).
    session::SessionWriter writer(o.saveSession,
                                  active.frames.empty() ? core::sr300Intrinsics() : active.frames.front().intrinsics);
    for (const auto& f : active.frames) {
      session::Frame frame;
      frame.info.index = f.index;
      frame.info.stamp = f.stamp;
      frame.info.joints = f.joints;
      frame.color = f.color;
      frame.depth = f.depth;
      frame.reportedPose = f.reportedPose;
      writer.add(frame);
    }
    writer.finish({{"source", "ros camera"}, {"mount", robot::mountToJson(mount)}});
  } else if (!o.saveSession.empty()) {
    sim::SimulatedSession session;
    session.spec = spec;
    session.options = simulation;
    session.scene = scene;
    std::vector<core::Pose> cameras;
    for (auto& f : active.frames) {
      sim::SimulatedView view;
      view.index = f.index;
      view.stamp = f.stamp;
      view.frame.color = f.color;
      view.frame.depth = f.depth;
      view.frame.labels = f.labels.value_or(core::ImageU16{});
      if (f.joints) {
        view.joints = robot::jointsFromArray(*f.joints);
      }
      view.truePose = f.truePose.value_or(core::Pose::Identity());
      view.reportedPose = f.reportedPose.value_or(view.truePose);
      cameras.push_back(view.truePose);
      session.views.push_back(std::move(view));
    }
    session.visibleFractions = sim::appleVisibleFractions(sensor->caster(), simulation.intrinsics, cameras,
                                                          simulation.noise.minRange, simulation.noise.maxRange);
    sim::writeSimulatedSession(session, o.saveSession);
  }
  nlohmann::json contacts = nullptr;  // through armd the arm's side knows; in process the true scene is checked
  if (world.contacts) {
    const simrig::ContactCounts c = world.contacts->counts();
    contacts = {{"moves_checked", c.moves},
                {"fixed_obstacles", c.fixedContacts},
                {"canopy", c.canopyContacts},
                {"descriptions", c.descriptions}};
    if (c.fixedContacts > 0) {
      printWarning(std::to_string(c.fixedContacts) + " executed move(s) touched a post, wire, the floor or the wall");
    }
  }
  return {{"preset", name},
          {"mount", robot::mountToJson(mount)},
          {"mount_file", o.mountFile},
          {"contacts", contacts},
          {"views", o.views},
          {"views_captured", active.views.size()},
          {"seed", o.seed},
          {"selection", o.selection},
          {"planner", o.planner},
          {"armd", o.armd},
          {"arm", controller.describe()},
          {"camera", rosCamera ? rosCamera->describe() : world.camera->describe()},
          {"moves", moves},
          {"fk_error_mm", o.fkErrorMm},
          {"fk_error_deg", o.fkErrorDeg},
          {"warnings", active.warnings}};
}

}  // namespace

void addScanCommands(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ScanOptions>();
  CLI::App* scan =
      app.add_subcommand("scan", "Register, filter and over-segment a recorded or simulated scan into a run folder");
  auto* preset = scan->add_option("--preset", o->preset,
                                  "Simulate a scan of a scene preset (trellis-demo, trellis-dense, single-apple)");
  auto* session = scan->add_option("--session", o->session, "A session folder (recorded or simulated)");
  preset->excludes(session);
  addSceneOption(*scan, preset, o->preset);
  scan->get_option("--scene")->excludes(session);
  scan->add_option("--views", o->views, "Views to simulate (with --preset)")
      ->capture_default_str()
      ->check(CLI::Range(1, 200));
  scan->add_option("--seed", o->seed, "Seed of the simulated scan")->capture_default_str();
  scan->add_option("--fk-error-mm", o->fkErrorMm, "Simulated FK position error per view (mm)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  scan->add_option("--fk-error-deg", o->fkErrorDeg, "Simulated FK orientation error per view (deg)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 20.0));
  scan->add_option("--save-session", o->saveSession, "Also write the simulated session to this folder");
  scan->add_option("--selection", o->selection,
                   "Next-view rule of a simulated scan: farthest (the paper), information (entropy and unseen apple "
                   "surface), or pattern (a precomputed grid of poses, no planning)")
      ->capture_default_str()
      ->check(CLI::IsMember({"farthest", "information", "pattern"}));
  scan->add_flag("--stream-posterior", o->streamPosterior,
                 "Update the posterior after every view, continuing the last one's chains (information selection "
                 "always does); the final segmentation then continues it instead of starting over");
  scan->add_option("--planner", o->planner, "Arm planner for the moves between views")
      ->capture_default_str()
      ->check(CLI::IsMember(planning::plannerNames()));
  scan->add_option("--armd", o->armd, "Drive the arm through pomeseg-armd at HOST:PORT (default: in process)");
  scan->add_option("--mount", o->mountFile,
                   "Mount file: where the camera sits on the hand (pomeseg-cli calibrate hand-eye writes one; "
                   "default: the nominal bracket). Give pomeseg-armd the same file");
  scan->add_option("--camera", o->camera,
                   "Where the frames come from in an active scan: sim (the simulated SR300 at the arm's pose) or ros "
                   "(colour, aligned depth and CameraInfo topics; poses from /robot/joint_states)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "ros"}));
  scan->add_option("--ros-color", o->rosCamera.colorTopic, "ros camera: colour topic")->capture_default_str();
  scan->add_option("--ros-depth", o->rosCamera.depthTopic, "ros camera: depth aligned to colour")
      ->capture_default_str();
  scan->add_option("--ros-info", o->rosCamera.infoTopic, "ros camera: the colour CameraInfo")->capture_default_str();
  scan->add_option("--ros-depth-units", o->rosCamera.depthUnits, "ros camera: metres per 16UC1 unit (32FC1 is metres)")
      ->capture_default_str()
      ->check(CLI::Range(1e-7, 1.0));
  scan->add_option("--ros-sync-ms", o->rosCamera.syncMs, "ros camera: largest colour / depth stamp difference (ms)")
      ->capture_default_str();
  scan->add_option("--ros-timeout", o->rosCamera.timeout, "ros camera: seconds to wait for CameraInfo and each frame")
      ->capture_default_str();
  scan->add_option("--token-file", o->tokenFile, "File holding pomeseg-armd's shared secret");
  scan->add_option("--out", o->out, "Run folder to write")->required();
  scan->add_option("--config", o->config, "Pipeline configuration (JSON; see docs/perception.md)");
  addSegmentationOptions(scan, *o);
  addIdealOption(*scan, o->ideal);
  scan->add_flag("--json", o->json, "Print one JSON summary object");
  scan->add_flag("--quiet", o->quiet, "No progress on stderr");
  scan->callback([o, &action] {
    action = [o] {
      if (o->camera == "ros" && (!o->session.empty() || (o->selection == "pattern" && o->armd.empty()))) {
        throw core::InputError("--camera ros", !o->session.empty()
                                                   ? "the frames come from --session; a ROS camera drives a live scan"
                                                   : "the fixed pattern renders the simulated camera; use --selection "
                                                     "farthest or information with a ROS camera");
      }
      if (o->selection == "pattern" && !o->armd.empty()) {
        throw core::InputError("--selection pattern",
                               "runs the simulated arm in process; with --armd use --selection "
                               "farthest or information");
      }
      io::requireCreatable(o->out);  // before the scan, not after it
      const bool sessionFolder = !o->session.empty() && std::filesystem::is_directory(o->session);
      const scan::RunConfig config =
          loadConfig(*o, 0.0, sessionFolder ? session::SessionReader(o->session).camera().cameraProfile : "");
      StderrProgress sink("scan", !o->quiet && !o->json);
      const core::Progress progress(sink, "scan");
      perception::ScanPipeline pipeline(config.pipeline);
      nlohmann::json input;
      std::optional<segmentation::SegmentationResult> posterior;  // an active scan's streamed posterior
      if (!o->session.empty()) {
        std::filesystem::path sessionDir = o->session;
        nlohmann::json bag;
        if (std::filesystem::path(o->session).extension() == ".bag") {
          // A RealSense recording: converted into RUN/session, then played back like any session.
          sessionDir = std::filesystem::path(o->out) / "session";
          std::filesystem::create_directories(o->out);
          bag = importBagSession(o->session, sessionDir, {}, true);
        }
        devices::SessionCamera camera(sessionDir);
        input = {{"session", o->session}, {"frames", camera.reader().size()}};
        if (!bag.is_null()) {
          input["bag"] = bag;
        }
        std::optional<robot::MountRecord> remount;
        if (!o->mountFile.empty()) {  // the recorded joints, composed with this mount instead of the recorder's
          remount = mountOf(*o);
          input["mount"] = robot::mountToJson(*remount);
          input["mount_file"] = o->mountFile;
        }
        std::size_t i = 0;
        while (auto frame = camera.grab({})) {
          ++i;
          progress.report(0.5 * static_cast<double>(i - 1) / camera.reader().size(), "view " + std::to_string(i));
          if (remount) {
            frame->reportedPose = cameraPoseWith(*frame, remount->mount);
          }
          (void)pipeline.addView(*frame);
        }
      } else if (o->selection != "pattern" || !o->armd.empty()) {
        input = activeScan(*o, config.segmentation, pipeline, progress.subStage("active scan", 0.0, 0.5), posterior);
      } else {
        const std::string name = o->preset.empty() ? "trellis-demo" : o->preset;
        sim::SceneSpec spec = sim::loadScene(name, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
        sim::SimulationOptions options;
        options.views = o->views;
        options.seed = o->seed;
        options.fkError = {o->fkErrorMm / 1000.0, o->fkErrorDeg * std::numbers::pi / 180.0, o->seed};
        options.mount = mountOf(*o).mount;
        sim::turnOffEffects(idealEffects(o->ideal), options, spec);
        const sim::SimulatedSession simulated =
            simrig::simulateAimedSession(spec, options, progress.subStage("simulate", 0.0, 0.2));
        if (!o->saveSession.empty()) {
          sim::writeSimulatedSession(simulated, o->saveSession);
        }
        input = {{"preset", name},
                 {"mount", robot::mountToJson(mountOf(*o))},
                 {"mount_file", o->mountFile},
                 {"views", o->views},
                 {"seed", o->seed},
                 {"fk_error_mm", o->fkErrorMm},
                 {"fk_error_deg", o->fkErrorDeg}};
        for (const auto& view : simulated.views) {
          progress.report(0.2 + 0.3 * view.index / static_cast<double>(simulated.views.size()),
                          "view " + std::to_string(view.index + 1));
          (void)pipeline.addView(sim::frameOf(view, options.intrinsics));
        }
      }
      const perception::PipelineResult result = pipeline.finish(progress.subStage("map", 0.5, 0.55));
      input["camera_defaults"] = scan::cameraDefaultsReport(config.camera, "--camera-profile");
      perception::writeRunFolder(o->out, result, input);
      // Each part's normal is oriented towards the cameras that saw it (the map's "view" field).
      // A scan that streamed its posterior continues it (scan::segmentScan); otherwise the chains start afresh.
      const segmentation::SegmentationResult seg =
          scan::segmentScan(result, config.segmentation, posterior, progress.subStage("segment", 0.55, 1.0));
      segmentation::writeSegmentation(o->out, seg, perception::segmentationJson(result.parts));
      printSummary(*o, result, seg);
      return 0;
    };
  });

  CLI::App* segment =
      app.add_subcommand("segment", "Filter and over-segment one point cloud (PCD/PLY) into a run folder");
  segment->add_option("--cloud", o->cloud, "Point cloud file (.pcd or .ply), with or without colour")->required();
  segment->add_option("--out", o->out, "Run folder to write")->required();
  segment->add_option("--config", o->config, "Pipeline configuration (JSON)");
  segment->add_option("--seed", o->seed, "Seed of the Gibbs sampler")->capture_default_str();
  segment
      ->add_option("--viewpoint", o->viewpoint, "Where the sensor was (x y z), to orient normals; default the origin")
      ->expected(3);
  addSegmentationOptions(segment, *o);
  segment->add_flag("--json", o->json, "Print one JSON summary object");
  segment->add_flag("--quiet", o->quiet, "No progress on stderr");
  segment->callback([o, &action] {
    action = [o] {
      io::requireCreatable(o->out);
      const io::LoadedCloud loaded = io::readCloud(o->cloud);
      const Eigen::Vector3d viewpointGuess = o->viewpoint.size() == 3
                                                 ? Eigen::Vector3d(o->viewpoint[0], o->viewpoint[1], o->viewpoint[2])
                                                 : Eigen::Vector3d::Zero();
      const scan::RunConfig config = loadConfig(*o, medianRange(loaded.cloud, viewpointGuess, o->cameraProfile));
      StderrProgress sink("segment", !o->quiet && !o->json);
      const core::Progress progress(sink, "segment");
      perception::PipelineResult result =
          perception::processCloud(loaded.cloud, config.pipeline, progress.subStage("map", 0.0, 0.2));
      for (const auto& w : loaded.warnings) {
        result.warnings.push_back(o->cloud + ": " + w);
      }
      perception::writeRunFolder(o->out, result,
                                 {{"cloud", o->cloud},
                                  {"points", loaded.info.points},
                                  {"camera_defaults", scan::cameraDefaultsReport(config.camera, "--camera-profile")}});
      const Eigen::Vector3d viewpoint = o->viewpoint.size() == 3
                                            ? Eigen::Vector3d(o->viewpoint[0], o->viewpoint[1], o->viewpoint[2])
                                            : Eigen::Vector3d::Zero();
      const auto seg = segmentAndWrite(*o, config, result, segmentation::SensorViewpoints{viewpoint, {}},
                                       progress.subStage("segment", 0.2, 1.0));
      printSummary(*o, result, seg);
      return 0;
    };
  });

  CLI::App* config =
      app.add_subcommand("config", "Print the default pipeline configuration (JSON) to start a --config file from");
  config->callback([&action] {
    action = [] {
      std::cout << scan::runConfigToJson().dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
