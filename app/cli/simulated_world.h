/// @brief SimulatedWorld: the orchard, SR300 and Sawyer of a preset for the CLI's active scans (in process or through
/// pomeseg-armd).
#pragma once

#include "engine/devices/arm_backend.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/motion_service.h"
#include "engine/devices/simulated_camera.h"
#include "engine/io/data_paths.h"
#include "engine/scan/active_scan.h"
#include "engine/sim/planning_scene_builder.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"
#include "engine/sim/trellis_generator.h"

#include <memory>
#include <numbers>
#include <string>

namespace pomeseg::cli {

/// Threading: built and used by the command's thread.
struct SimulatedWorld {
  sim::SceneSpec spec;
  sim::SimulationOptions simulation;
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::Sr300Simulator> sensor;
  std::unique_ptr<devices::ArmController> arm;
  std::unique_ptr<devices::SimulatedCamera> camera;
};

/// The preset's scene for `seed`, the simulated SR300 with the given FK error, and the arm: the
/// in-process motion service on a simulated Sawyer, or an armd client when `armd` is set.
inline SimulatedWorld makeSimulatedWorld(const std::string& preset, std::uint64_t seed, double fkErrorMm,
                                         double fkErrorDeg, const std::string& armd = {},
                                         const std::string& token = {}) {
  SimulatedWorld w;
  w.spec = sim::loadPreset(preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
  w.simulation.seed = seed;
  w.simulation.fkError = {fkErrorMm / 1000.0, fkErrorDeg * std::numbers::pi / 180.0, seed};
  w.scene = std::make_shared<const sim::Scene>(sim::generateScene(w.spec, seed));
  w.sensor = std::make_shared<const sim::Sr300Simulator>(w.scene, w.simulation.intrinsics, w.simulation.noise);
  if (armd.empty()) {
    w.arm = std::make_unique<devices::MotionService>(
        std::make_shared<devices::SimulatedArmBackend>(std::make_shared<sim::SimulatedArm>()),
        sim::planningSceneOf(*w.scene, {.trueCanopy = false}));
  } else {
    w.arm = std::make_unique<devices::ArmdClient>(devices::ArmdEndpoint::parse(armd, "--armd"), token);
  }
  devices::ArmController* controller = w.arm.get();
  w.camera = std::make_unique<devices::SimulatedCamera>(
      w.sensor, [controller] { return controller->state().joints; }, robot::SawyerModel{}, w.simulation.mount,
      w.simulation.fkError, seed);
  return w;
}

}  // namespace pomeseg::cli
