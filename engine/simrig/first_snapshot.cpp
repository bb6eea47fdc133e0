#include "engine/simrig/first_snapshot.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/perception/back_projection.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/sim/scene.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"

#include <memory>

namespace pomeseg::simrig {

sim::ScanAim aimFromFirstSnapshot(const sim::SceneSpec& spec, const sim::SimulationOptions& options,
                                  const std::stop_token& stop) {
  const robot::SawyerModel model;
  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  const core::Pose start = robot::startViewFacingTheRow();
  const robot::IkResult ik = robot::solveIk(model, start, options.mount.handToCamera, {neutral}, {}, stop);
  if (!ik.success) {
    throw core::InputError("start view", "the arm cannot reach the start view facing the row");
  }
  const auto scene = std::make_shared<const sim::Scene>(sim::generateScene(spec, options.seed));
  const sim::Sr300Simulator camera(scene, options.intrinsics, options.noise, options.light);
  const sim::CameraPoses poses =
      sim::cameraPoses(model, ik.q, options.mount, options.fkError, options.calibration.seeded(options.seed), 0x5A0F);
  const core::Pose& truePose = poses.truth;
  const sim::RenderedFrame frame = camera.render(truePose, core::mix64(options.seed ^ 0x5A0FULL), options.threads);
  // The arm reports where it thinks the camera is; the snapshot is placed there, error and all.
  const core::Pose& reported = poses.reported;
  const core::PointCloud snapshot = perception::backProject(frame.depth, &frame.color, options.intrinsics, reported);
  const auto plane = planning::fitTrellisPlane(snapshot);
  if (!plane) {
    throw core::InputError("scan", "no trellis plane in the first snapshot: is the camera facing the canopy?");
  }
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(plane->normal).normalized();
  const Eigen::Vector3d middle = plane->point + 0.5 * (plane->extentAlong.x() + plane->extentAlong.y()) * along;
  return {plane->point.x(), middle.y()};
}

sim::SimulatedSession simulateAimedSession(const sim::SceneSpec& spec, sim::SimulationOptions options,
                                           const core::Progress& progress, const std::stop_token& stop) {
  if (!options.aim) {
    progress.report(0.0, "first snapshot: aiming the scan");
    options.aim = aimFromFirstSnapshot(spec, options, stop);
  }
  return sim::simulateSession(spec, options, progress, stop);
}

}  // namespace pomeseg::simrig
