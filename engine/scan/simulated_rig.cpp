#include "engine/scan/simulated_rig.h"

#include "engine/devices/arm_backend.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/motion_service.h"
#include "engine/sim/planning_scene_builder.h"
#include "engine/sim/trellis_generator.h"

#include <numbers>

namespace pomeseg::scan {

SimulatedRig makeSimulatedRig(const RigOptions& options, const std::filesystem::path& datasets) {
  SimulatedRig rig;
  rig.spec = sim::loadPreset(options.preset, datasets);
  rig.simulation.seed = options.seed;
  rig.simulation.fkError = {options.fkErrorMm / 1000.0, options.fkErrorDeg * std::numbers::pi / 180.0, options.seed};
  rig.scene = std::make_shared<const sim::Scene>(sim::generateScene(rig.spec, options.seed));
  rig.sensor = std::make_shared<const sim::Sr300Simulator>(rig.scene, rig.simulation.intrinsics, rig.simulation.noise);
  if (options.armd.empty()) {
    rig.arm = std::make_unique<devices::MotionService>(
        std::make_shared<devices::SimulatedArmBackend>(std::make_shared<sim::SimulatedArm>()),
        sim::planningSceneOf(*rig.scene, {.trueCanopy = false}));
  } else {
    rig.arm =
        std::make_unique<devices::ArmdClient>(devices::ArmdEndpoint::parse(options.armd, "--armd"), options.token);
  }
  devices::ArmController* controller = rig.arm.get();
  rig.camera = std::make_unique<devices::SimulatedCamera>(
      rig.sensor, [controller] { return controller->state().joints; }, robot::SawyerModel{}, rig.simulation.mount,
      rig.simulation.fkError, options.seed);
  return rig;
}

}  // namespace pomeseg::scan
