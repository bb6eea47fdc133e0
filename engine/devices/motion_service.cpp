#include "engine/devices/motion_service.h"

#include "engine/core/error.h"
#include "engine/planning/collision_free_ik.h"
#include "engine/robot/inverse_kinematics.h"

#include <chrono>
#include <cmath>

namespace pomeseg::devices {
namespace {

constexpr double kPathStartTolerance = 1e-3;  ///< rad: a given path's first waypoint vs the arm's joints

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

MoveResult failure(std::string stage, std::string reason, MoveResult result = {}) {
  result.success = false;
  result.stage = std::move(stage);
  result.reason = std::move(reason);
  return result;
}

/// Why a given path cannot be followed from `start`, or nullopt.
std::optional<std::string> pathProblem(const robot::SawyerModel& model, const std::vector<robot::JointVector>& path,
                                       const robot::JointVector& start) {
  if (path.size() < 2) {
    return "a joint path needs at least two waypoints";
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) {
      return "path waypoint " + std::to_string(i) + " is not finite";
    }
    if (const auto v = model.limitViolation(path[i])) {
      return "path waypoint " + std::to_string(i) + ": " + *v;
    }
  }
  if ((path.front() - start).cwiseAbs().maxCoeff() > kPathStartTolerance) {
    return "the path does not start at the arm's joints (it moved since the preview?)";
  }
  return std::nullopt;
}

}  // namespace

MotionService::MotionService(std::shared_ptr<ArmBackend> backend, planning::PlanningScene fixedScene,
                             MotionOptions options)
    : backend_(std::move(backend)), fixedScene_(std::move(fixedScene)), options_(std::move(options)) {
  body_ = std::make_shared<const planning::RobotBody>(backend_->model(), options_.mount);
  context_ = std::make_shared<const planning::PlanningContext>(
      planning::makePlanningContext(fixedScene_, body_, options_.padding));
}

std::shared_ptr<const planning::PlanningContext> MotionService::context() const {
  const std::lock_guard lock(contextMutex_);
  return context_;
}

ArmState MotionService::state() {
  ArmState s;
  s.joints = backend_->joints();
  s.camera = robot::cameraPose(backend_->model(), s.joints, options_.mount);
  {
    const std::lock_guard lock(stopMutex_);
    s.moving = moving_;
  }
  s.backend = backend_->describe();
  return s;
}

void MotionService::stop() {
  const std::lock_guard lock(stopMutex_);
  currentStop_.request_stop();
}

void MotionService::setCanopy(const std::vector<Eigen::Vector3f>& centres, double voxel) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw core::InputError("voxel", "must be a positive number of metres");
  }
  planning::PlanningScene scene = fixedScene_;
  scene.canopyVoxel = voxel;
  scene.canopy.reserve(centres.size());
  for (const auto& c : centres) {
    if (!c.allFinite()) {
      throw core::InputError("centres", "a canopy voxel has a non-finite coordinate");
    }
    scene.canopy.push_back(c);
  }
  auto context =
      std::make_shared<const planning::PlanningContext>(planning::makePlanningContext(scene, body_, options_.padding));
  const std::lock_guard lock(contextMutex_);
  context_ = std::move(context);
}

MoveResult MotionService::move(const MoveRequest& request, const std::stop_token& stop) {
  std::unique_lock moveLock(moveMutex_, std::try_to_lock);
  if (!moveLock.owns_lock()) {
    return failure("request", "busy: another move is running");
  }
  const int targets = (request.camera ? 1 : 0) + (request.joints ? 1 : 0) + (request.path.empty() ? 0 : 1);
  if (targets != 1) {
    return failure("request", "give exactly one of a camera pose, joint targets and a joint path");
  }
  if (!(request.timeout > 0.0) || request.timeout > options_.maxTimeout) {
    return failure("request", "timeout must be in (0, " + std::to_string(options_.maxTimeout) + "] s");
  }
  if (!(request.speedScale > 0.0) || request.speedScale > 1.0) {
    return failure("request", "speed_scale must be in (0, 1]");
  }
  std::stop_token token;
  {
    const std::lock_guard lock(stopMutex_);
    currentStop_ = std::stop_source();
    token = currentStop_.get_token();
    moving_ = true;
  }
  struct Clear {
    MotionService& self;
    ~Clear() {
      const std::lock_guard lock(self.stopMutex_);
      self.moving_ = false;
    }
  } clear{*this};
  std::stop_source combined;
  const std::stop_callback fromCaller(stop, [&combined] { combined.request_stop(); });
  const std::stop_callback fromStop(token, [&combined] { combined.request_stop(); });

  const auto context = this->context();
  const robot::SawyerModel& model = backend_->model();
  MoveResult result;
  const robot::JointVector start = backend_->joints();
  if (!request.path.empty()) {
    if (const auto problem = pathProblem(model, request.path, start)) {
      return failure("request", *problem);
    }
    result.planner = "given path";
    result.path = request.path;
    return timeValidateAndExecute(request, *context, std::move(result), combined.get_token());
  }
  robot::JointVector goal;
  const auto ikStart = std::chrono::steady_clock::now();
  if (request.joints) {
    goal = *request.joints;
    if (!goal.allFinite()) {
      return failure("request", "joint targets must be finite numbers");
    }
    if (const auto v = model.limitViolation(goal)) {
      return failure("request", *v);
    }
  } else {
    if (!request.camera->matrix().allFinite()) {
      return failure("request", "the camera pose must be finite");
    }
    const robot::IkResult ik = planning::collisionFreeIk(model, *request.camera, options_.mount.handToCamera,
                                                         *context->checker, {start}, 6, 1, combined.get_token());
    result.ikMs = msSince(ikStart);
    if (!ik.success) {
      return failure("ik", "no inverse kinematics solution for the camera pose: " + ik.reason, result);
    }
    goal = ik.q;
  }
  if (const planning::CollisionReport r = context->checker->check(goal); r.collision) {
    return failure("ik", "the target posture is in collision: " + r.what, result);
  }
  std::unique_ptr<planning::Planner> planner;
  try {
    planner = planning::makePlanner(request.planner, *context);
  } catch (const core::InputError& e) {
    return failure("request", e.reason(), result);
  }
  planning::PlanRequest plan;
  plan.start = start;
  plan.goal = goal;
  plan.timeout = request.timeout;
  const auto planStart = std::chrono::steady_clock::now();
  const planning::PlanResult planned = planner->plan(plan, combined.get_token());
  result.planMs = msSince(planStart);
  result.attempts = planned.attempts;
  result.planner = planned.planner;
  result.path = planned.path;
  if (!planned.success) {
    return failure("plan", planned.cancelled ? "stopped while planning" : planned.reason, result);
  }
  return timeValidateAndExecute(request, *context, std::move(result), combined.get_token());
}

MoveResult MotionService::timeValidateAndExecute(const MoveRequest& request, const planning::PlanningContext& context,
                                                 MoveResult result, const std::stop_token& stop) {
  const robot::SawyerModel& model = backend_->model();
  const auto timingStart = std::chrono::steady_clock::now();
  planning::TimeParameterizationOptions timing = options_.timing;
  timing.velocityScale = request.speedScale;
  timing.accelerationScale = request.speedScale;
  robot::JointTrajectory trajectory;
  std::string invalid;
  // Blends cut corners: if the timed path leaves the validated corridor, blend tighter.
  for (const double deviation : {timing.maxDeviation, 0.25 * timing.maxDeviation, 0.02 * timing.maxDeviation}) {
    timing.maxDeviation = deviation;
    trajectory = planning::timeParameterize(model, result.path, timing);
    std::vector<robot::JointVector> positions;
    for (const auto& p : trajectory.points) {
      positions.push_back(p.positions);
    }
    const planning::CollisionReport r = context.checker->checkPath(positions, context.validationResolution);
    invalid = r.collision ? "the timed trajectory is in collision: " + r.what : std::string();
    if (invalid.empty()) {
      const planning::LimitUsage usage = planning::limitUsage(model, trajectory);
      if (usage.velocity > request.speedScale * 1.05 + 1e-9 || usage.acceleration > request.speedScale * 1.5 + 1e-9) {
        invalid = "the timed trajectory exceeds the joint limits (velocity " + std::to_string(usage.velocity) +
                  ", acceleration " + std::to_string(usage.acceleration) + " of the limits)";
      }
    }
    if (invalid.empty()) {
      break;
    }
  }
  if (invalid.empty()) {
    if (const auto problem = backend_->validate(trajectory)) {
      invalid = "rejected by the arm: " + *problem;
    }
  }
  result.timingMs = msSince(timingStart);
  result.trajectoryDuration = trajectory.duration();
  result.trajectoryPoints = trajectory.points.size();
  if (!invalid.empty()) {
    return failure("validate", invalid, result);
  }
  if (!request.execute) {
    result.success = true;
    result.stage = "planned";
    result.finalJoints = result.path.back();
    return result;
  }
  if (stop.stop_requested()) {
    return failure("execute", "stopped before the motion", result);
  }
  const auto executeStart = std::chrono::steady_clock::now();
  robot::ExecutionResult executed;
  try {
    executed = backend_->execute(trajectory, stop);
  } catch (const core::InputError& e) {
    // The arm could not be reached at all (a real robot's master or driver gone): a failed move, not a failed call.
    return failure("execute", e.what(), result);
  }
  result.executeSeconds = msSince(executeStart) / 1000.0;
  result.finalJoints = executed.finalJoints;
  if (!executed.ok()) {
    return failure(
        "execute",
        std::string(robot::executionCodeName(executed.code)) + (executed.reason.empty() ? "" : ": " + executed.reason),
        result);
  }
  result.success = true;
  result.stage = "done";
  return result;
}

}  // namespace pomeseg::devices
