/// @brief ArmController: what the scan asks of the arm (state, move the camera to a pose, stop), in process or through
/// pomeseg-armd.
#pragma once

#include "engine/core/pose.h"
#include "engine/planning/planner.h"
#include "engine/robot/sawyer.h"

#include <Eigen/Core>

#include <optional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::devices {

struct ArmState {
  robot::JointVector joints = robot::JointVector::Zero();
  core::Pose camera = core::Pose::Identity();  ///< camera optical frame in base, by forward kinematics
  bool moving = false;
  std::string backend;  ///< e.g. "simulated Sawyer"
};

struct MoveRequest {
  std::optional<core::Pose> camera;          ///< target camera pose, or
  std::optional<robot::JointVector> joints;  ///< target joints, or
  /// a joint path to follow (from a preview: it must start at the arm's joints; exactly one of
  /// the three). It is validated like a planned one, never executed unchecked.
  std::vector<robot::JointVector> path;
  /// false: plan, time and validate only, and return the path (stage "planned") — the preview.
  bool execute = true;
  std::string planner = "ranked+rrt";
  double timeout = 2.0;     ///< s of planning
  double speedScale = 0.5;  ///< of the velocity and acceleration limits (0, 1]
};

/// Where a move ended: "request", "ik", "plan", "validate", "execute", "done", or "planned" (a
/// successful move with execute = false).
struct MoveResult {
  bool success = false;
  std::string stage;
  std::string reason;   ///< empty on success
  std::string planner;  ///< the planner whose path was executed
  std::vector<planning::PlannerAttempt> attempts;
  double ikMs = 0.0;
  double planMs = 0.0;
  double timingMs = 0.0;            ///< time parameterisation and validation
  double executeSeconds = 0.0;      ///< wall time of the execution
  double trajectoryDuration = 0.0;  ///< s of motion
  std::size_t trajectoryPoints = 0;
  robot::JointVector finalJoints = robot::JointVector::Zero();
  std::vector<robot::JointVector> path;  ///< the planned joint path (for previews)
};

/// Threading: state() and stop() may be called from any thread at any time, also while move()
/// runs on another; one move() at a time (a second concurrent move() fails with "busy").
class ArmController {
 public:
  virtual ~ArmController() = default;
  ArmController() = default;
  ArmController(const ArmController&) = delete;
  ArmController& operator=(const ArmController&) = delete;

  /// Throws core::InputError when the arm cannot be reached (lost connection), with the reason.
  [[nodiscard]] virtual ArmState state() = 0;
  /// Plans, validates and executes; a failure is a result, not an exception, except a lost
  /// connection (core::InputError). A stop request (token or stop()) halts the arm.
  [[nodiscard]] virtual MoveResult move(const MoveRequest& request, const std::stop_token& stop = {}) = 0;
  /// Halts any motion now.
  virtual void stop() = 0;
  /// The canopy as seen in the map (occupied voxel centres of `voxel` m): added to the fixed obstacles.
  virtual void setCanopy(const std::vector<Eigen::Vector3f>& centres, double voxel) = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace pomeseg::devices
