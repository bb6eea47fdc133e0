/// @brief simulateSession: drives the simulated Sawyer through scan views and renders the SR300 at each.
#pragma once

#include "engine/core/progress.h"
#include "engine/core/rgbd_frame.h"
#include "engine/robot/kinematics.h"
#include "engine/sim/scan_poses.h"
#include "engine/sim/scene.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/simulated_arm.h"
#include "engine/sim/sr300_simulator.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::sim {

struct SimulationOptions {
  int views = 5;
  std::uint64_t seed = 1;  ///< scene layout, sensor noise and FK error all derive from it
  SensorNoise noise;
  Illumination light;  ///< the orchard's light and the colour camera's auto exposure (realistic by default)
  FkError fkError{0.003, 0.3 * 3.14159265358979 / 180.0, 1};  ///< 3 mm / 0.3° per view by default
  Miscalibration calibration;  ///< the cell's fixed calibration errors (its seed is the session's: `seed`)
  robot::CameraMount mount;
  ScanPattern pattern;
  /// Where the pattern aims; required (simrig::simulateAimedSession estimates it from a first snapshot, as a real scan
  /// must; sim::trueAim is for tests that need ideal data).
  std::optional<ScanAim> aim;
  core::CameraIntrinsics intrinsics = core::sr300Intrinsics();
  double speedScale = 0.5;  ///< of the joint velocity / acceleration limits for moves between views
  double settleTime = 0.5;  ///< s at rest before each frame
  int threads = 0;          ///< render threads (0 = all cores)
};

struct SimulatedView {
  int index = 0;
  double stamp = 0.0;  ///< simulated seconds since the scan started
  RenderedFrame frame;
  robot::JointVector joints = robot::JointVector::Zero();
  core::Pose truePose = core::Pose::Identity();
  core::Pose reportedPose = core::Pose::Identity();
  robot::ExecutionResult move;  ///< how the arm got there
};

struct SimulatedSession {
  SceneSpec spec;
  SimulationOptions options;
  std::shared_ptr<const Scene> scene;
  std::vector<SimulatedView> views;
  std::vector<double> visibleFractions;  ///< per scene apple, over all views
  std::vector<std::string> warnings;
};

/// Generates the scene, plans reachable scan views around `options.aim` (core::InputError when it is not set), moves
/// the arm through the JTAS to each, and renders a frame there. Reports progress per view; a stop request ends it
/// with core::Cancelled.
[[nodiscard]] SimulatedSession simulateSession(const SceneSpec& spec, const SimulationOptions& options,
                                               const core::Progress& progress = {}, const std::stop_token& stop = {});

/// One simulated view as the frame a camera source would give (images, intrinsics, reported and true pose).
[[nodiscard]] core::RgbdFrame frameOf(const SimulatedView& view, const core::CameraIntrinsics& intrinsics);

/// Writes the session folder of docs/interfaces.md: session.json, color/, depth/,
/// labels/, poses.txt (reported, with FK error), scene_gt.json (apples with visible_fraction,
/// instances, true camera poses, noise model) and scene.json (the spec, for re-simulation).
void writeSimulatedSession(const SimulatedSession& session, const std::filesystem::path& directory,
                           bool overwrite = false);

}  // namespace pomeseg::sim
