#include "engine/sim/session_simulation.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/io/atomic_file.h"
#include "engine/robot/mount_file.h"
#include "engine/session/session_writer.h"
#include "engine/sim/trellis_generator.h"
#include "engine/sim/visibility.h"

#include <fstream>

namespace pomeseg::sim {

SimulatedSession simulateSession(const SceneSpec& spec, const SimulationOptions& options,
                                 const core::Progress& progress, const std::stop_token& stop) {
  if (!options.aim) {
    throw core::InputError("simulation",
                           "the scan has no aim: estimate it from a first snapshot "
                           "(simrig::simulateAimedSession) or, for ideal data, use sim::trueAim");
  }
  SimulatedSession result;
  result.spec = spec;
  result.options = options;
  progress.report(0.0, "generating the scene");
  auto scene = std::make_shared<const Scene>(generateScene(spec, options.seed));
  result.scene = scene;
  const Sr300Simulator camera(scene, options.intrinsics, options.noise, options.light);
  core::throwIfStopRequested(stop);

  progress.report(0.05, "planning scan views");
  const robot::SawyerModel model;
  SimulatedArm arm(model);
  const std::vector<ScanView> plan = planScanViews(*options.aim, options.pattern, options.views, model, options.mount,
                                                   arm.joints(), result.warnings, stop);
  double clock = 0.0;
  std::vector<core::Pose> cameras;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    core::throwIfStopRequested(stop);
    progress.report(0.1 + 0.8 * static_cast<double>(i) / plan.size(),
                    "view " + std::to_string(i + 1) + " of " + std::to_string(plan.size()));
    SimulatedView view;
    view.index = static_cast<int>(i);
    const robot::JointTrajectory move =
        robot::straightLineTrajectory(model, arm.joints(), plan[i].joints, options.speedScale);
    view.move = arm.execute(move, stop);
    if (view.move.code == robot::ExecutionCode::Preempted) {
      throw core::Cancelled{};
    }
    if (!view.move.ok()) {
      throw core::InputError("simulation",
                             "the arm could not reach view " + std::to_string(i) + ": " + view.move.reason);
    }
    clock += view.move.duration + options.settleTime;
    view.stamp = clock;
    view.joints = arm.joints();
    const CameraPoses poses =
        cameraPoses(model, view.joints, options.mount, options.fkError, options.calibration.seeded(options.seed), i);
    view.truePose = poses.truth;
    view.reportedPose = poses.reported;
    view.frame = camera.render(view.truePose, core::mix64(options.seed ^ (0x5A17ULL + i)), options.threads);
    cameras.push_back(view.truePose);
    result.views.push_back(std::move(view));
  }
  progress.report(0.92, "computing apple visibility");
  result.visibleFractions = appleVisibleFractions(camera.caster(), options.intrinsics, cameras, options.noise.minRange,
                                                  options.noise.maxRange);
  progress.report(1.0, "done");
  return result;
}

core::RgbdFrame frameOf(const SimulatedView& view, const core::CameraIntrinsics& intrinsics) {
  core::RgbdFrame f;
  f.index = view.index;
  f.stamp = view.stamp;
  f.color = view.frame.color;
  f.depth = view.frame.depth;
  f.labels = view.frame.labels;
  f.intrinsics = intrinsics;
  f.reportedPose = view.reportedPose;
  f.truePose = view.truePose;
  return f;
}

void writeSimulatedSession(const SimulatedSession& s, const std::filesystem::path& directory, bool overwrite) {
  session::SessionWriter writer(directory, s.options.intrinsics, overwrite);
  for (const SimulatedView& view : s.views) {
    session::Frame frame;
    frame.info.index = view.index;
    frame.info.stamp = view.stamp;
    frame.info.joints = robot::jointsToArray(view.joints);
    frame.color = view.frame.color;
    frame.depth = view.frame.depth;
    frame.labels = view.frame.labels;
    frame.reportedPose = view.reportedPose;
    writer.add(frame);
  }
  writer.finish({{"source", "pomeseg simulator (Sawyer + SR300)"},
                 {"scene", s.spec.name},
                 {"seed", s.options.seed},
                 {"mount", robot::mountToJson({s.options.mount, "as configured", nullptr})}});

  session::SceneGroundTruth truth;
  for (std::size_t i = 0; i < s.scene->apples.size(); ++i) {
    const AppleTruth& a = s.scene->apples[i];
    truth.apples.push_back(
        {a.instanceId, a.centre, a.radius, s.visibleFractions.empty() ? 0.0 : s.visibleFractions[i], a.cluster});
  }
  for (const SceneObject& o : s.scene->objects) {
    truth.instances.push_back({o.instanceId, className(o.cls)});
  }
  for (const SimulatedView& view : s.views) {
    truth.truePoses.push_back(view.truePose);
  }
  const SensorNoise& n = s.options.noise;
  const Illumination& l = s.options.light;
  const Miscalibration& c = s.options.calibration;
  const CellErrors cell = cellErrors(c.seeded(s.options.seed));
  truth.metadata = {
      {"scene", s.spec.name},
      {"seed", s.options.seed},
      {"fk_error", {{"translation_m", s.options.fkError.translation}, {"rotation_rad", s.options.fkError.rotation}}},
      {"noise",
       {{"enabled", n.enabled},
        {"depth_sigma", "constant + linear * z + k * z^2"},
        {"k_per_m", n.depthNoiseK},
        {"constant_m", n.depthNoiseConstant},
        {"linear", n.depthNoiseLinear},
        {"range_m", {n.minRange, n.maxRange}},
        {"edge_threshold_m", n.edgeThreshold},
        {"flying_pixel_probability", n.flyingPixelProbability},
        {"flying_reach_out_of_range_m", n.flyingReachOutOfRange},
        {"edge_dropout_probability", n.edgeDropoutProbability},
        {"grazing_dropout_deg", {n.grazingStartDeg, n.grazingEndDeg}},
        {"dark_luminance", n.darkLuminance},
        {"random_dropout", n.randomDropout},
        {"color_sigma", n.colorSigma},
        {"exposure_jitter", n.exposureJitter},
        {"sunlight_dropout", n.sunlightDropout},
        {"sunlit_noise_gain", n.sunlitNoiseGain},
        {"correlated_noise_ratio", n.correlatedNoiseRatio},
        {"correlation_px", n.correlationPx},
        {"range_bias_k_per_m", n.rangeBiasK},
        {"incidence_bias_k_per_m", n.incidenceBiasK},
        {"color_shift_px", {n.colorShiftU, n.colorShiftV}},
        {"focal_error", n.focalError},
        {"principal_point_error_px", {n.principalPointErrorU, n.principalPointErrorV}}}},
      {"light",
       {{"realistic", l.realistic},
        {"cast_shadows", l.castShadows},
        {"specular", l.specular},
        {"leaf_sheen", l.leafSheen},
        {"white_balance_jitter", l.whiteBalanceJitter},
        {"exposure_sigma", l.exposureSigma},
        {"camera_saturation", l.cameraSaturation}}},
      {"calibration",
       {{"joint_offset_sigma_rad", c.jointOffsetSigma},
        {"hand_eye_translation_m", c.handEyeTranslation},
        {"hand_eye_rotation_rad", c.handEyeRotation},
        {"true_mount", robot::mountToJson({cell.mount, "the simulated cell's true mount", nullptr})},
        {"true_joint_offsets_rad", std::vector<double>(cell.jointOffsets.data(), cell.jointOffsets.data() + 7)}}},
      {"leaves_on_apples", s.spec.leavesOnApples}};
  session::writeSceneGroundTruth(directory, truth);
  io::replaceFileAtomically(directory / "scene.json", [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << sceneSpecToJson(s.spec) << '\n';
    if (!out) {
      throw core::InputError((directory / "scene.json").string(), "cannot write");
    }
  });
}

}  // namespace pomeseg::sim
