#include "engine/simrig/simulated_rig.h"

#include "engine/core/error.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/motion_service.h"
#include "engine/sim/realism.h"
#include "engine/sim/trellis_generator.h"
#include "engine/simrig/planning_scene_builder.h"
#include "engine/simrig/simulated_arm_backend.h"

#include <numbers>

namespace pomeseg::simrig {

namespace {

devices::MotionOptions motionWith(const robot::CameraMount& mount) {
  devices::MotionOptions motion;
  motion.mount = mount;
  return motion;
}

}  // namespace

SimulatedRig makeSimulatedRig(const RigOptions& options, const std::filesystem::path& datasets) {
  SimulatedRig rig;
  rig.spec = sim::loadScene(options.preset, datasets);
  rig.simulation.seed = options.seed;
  rig.simulation.mount = options.mount;
  rig.simulation.fkError = {options.fkErrorMm / 1000.0, options.fkErrorDeg * std::numbers::pi / 180.0, options.seed};
  sim::turnOffEffects(options.idealEffects, rig.simulation, rig.spec);
  rig.scene = std::make_shared<const sim::Scene>(sim::generateScene(rig.spec, options.seed));
  rig.sensor = std::make_shared<const sim::Sr300Simulator>(rig.scene, rig.simulation.intrinsics, rig.simulation.noise,
                                                           rig.simulation.light);
  if (!(options.realTimeFactor >= 0.0) || options.realTimeFactor > 100.0) {
    throw core::InputError("real-time factor", "must be 0 (as fast as possible) to 100");
  }
  if (options.armd.empty()) {
    auto arm = std::make_shared<sim::SimulatedArm>();
    rig.contacts = std::make_shared<ContactCheck>(*rig.scene);
    rig.arm = std::make_unique<devices::MotionService>(
        std::make_shared<SimulatedArmBackend>(arm, options.realTimeFactor, rig.contacts),
        planningSceneOf(*rig.scene, {.trueCanopy = false}), motionWith(options.mount));
    rig.liveJoints = [arm]() -> std::optional<robot::JointVector> { return arm->joints(); };
  } else {
    const devices::ArmdEndpoint endpoint = devices::ArmdEndpoint::parse(options.armd, "--armd");
    rig.arm = std::make_unique<devices::ArmdClient>(endpoint, options.token);
    // A move holds the first connection until it ends: the joints are read on their own.
    auto monitor = std::make_shared<devices::ArmdClient>(endpoint, options.token);
    rig.liveJoints = [monitor]() -> std::optional<robot::JointVector> {
      try {
        return monitor->state().joints;
      } catch (const core::InputError&) {
        return std::nullopt;
      }
    };
  }
  devices::ArmController* controller = rig.arm.get();
  rig.camera = std::make_unique<SimulatedCamera>(
      rig.sensor, [controller] { return controller->state().joints; }, robot::SawyerModel{}, rig.simulation.mount,
      rig.simulation.fkError, options.seed, rig.simulation.calibration.seeded(options.seed));
  return rig;
}

}  // namespace pomeseg::simrig
