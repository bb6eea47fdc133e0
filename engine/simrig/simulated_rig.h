/// @brief SimulatedRig: the simulated orchard, SR300 and Sawyer of a preset, wired for an active scan (arm in process
/// or through pomeseg-armd).
#pragma once

#include "engine/devices/arm_controller.h"
#include "engine/sim/scene.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/simrig/contact_check.h"
#include "engine/simrig/simulated_camera.h"

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::simrig {

/// Threading: built and used by one thread (the scan's worker).
struct SimulatedRig {
  sim::SceneSpec spec;
  sim::SimulationOptions simulation;
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::Sr300Simulator> sensor;
  std::unique_ptr<devices::ArmController> arm;
  std::unique_ptr<SimulatedCamera> camera;
  /// The arm's joints now, from any thread, also while a move runs on another (in process: the
  /// simulated Sawyer; armd: a second connection); nullopt when the arm cannot be reached.
  std::function<std::optional<robot::JointVector>()> liveJoints;
  /// In process: every executed move checked against the true scene (null through armd).
  std::shared_ptr<ContactCheck> contacts;
};

struct RigOptions {
  std::string preset = "trellis-demo";  ///< a preset name or a scene file (sim::loadScene)
  std::uint64_t seed = 1;
  double fkErrorMm = 3.0;
  double fkErrorDeg = 0.3;
  std::string armd;                       ///< HOST:PORT of pomeseg-armd; empty: the motion service in process
  std::string token;                      ///< armd's shared secret
  double realTimeFactor = 0.0;            ///< the in-process simulated arm: 0 as fast as possible, 1 real time
  std::vector<std::string> idealEffects;  ///< realism effects turned off (sim::realismEffects() names, or "all")
  /// The mount the software believes (a calibrated mount file): the simulated camera's reported poses and the motion
  /// service's camera body use it; the camera's true place on the hand is the simulated cell's (sim::cellErrors).
  robot::CameraMount mount;
};

/// The preset's scene for `seed` (from `datasets`/scenes), the simulated SR300 with the FK error,
/// and the arm: the in-process motion service over a simulated Sawyer (the trellis posts, wires,
/// floor and wall as fixed obstacles), or an armd client. The camera renders where the arm
/// controller says the arm is. Throws core::InputError (unknown preset, bad address).
[[nodiscard]] SimulatedRig makeSimulatedRig(const RigOptions& options, const std::filesystem::path& datasets);

}  // namespace pomeseg::simrig
