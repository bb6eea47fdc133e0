/// @brief Planner: the common interface of the arm's path planners (optimisers, RRT-Connect, Ranked) and their value
/// types.
#pragma once

#include "engine/planning/collision_checker.h"
#include "engine/planning/distance_field.h"
#include "engine/planning/robot_body.h"
#include "engine/robot/sawyer.h"

#include <memory>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::planning {

/// A joint-space motion query.
struct PlanRequest {
  robot::JointVector start = robot::JointVector::Zero();
  robot::JointVector goal = robot::JointVector::Zero();
  double timeout = 2.0;  ///< s of computation
};

/// How one planner of a Ranked run ended (for the GUI's planner panel and the bench).
struct PlannerAttempt {
  std::string planner;
  bool success = false;
  bool cancelled = false;
  double seconds = 0.0;
  std::string reason;
};

struct PlanResult {
  bool success = false;
  std::string planner;
  std::vector<robot::JointVector> path;  ///< start .. goal, collision-free densely between waypoints on success
  std::string reason;                    ///< why it failed (empty on success)
  double seconds = 0.0;                  ///< computation time
  int iterations = 0;
  bool cancelled = false;                ///< stopped through the stop token before finishing
  std::vector<PlannerAttempt> attempts;  ///< Ranked: every planner that ran (the winner included)
};

/// What every planner plans in: the robot, the scene as a distance field (optimisers) and as
/// FCL objects (validation, RRT).
///
/// Threading: immutable; share between planner threads (each planner copies the checker).
struct PlanningContext {
  std::shared_ptr<const RobotBody> body;
  std::shared_ptr<const DistanceField> field;
  std::shared_ptr<const CollisionChecker> checker;
  double validationResolution = 0.01;  ///< rad between dense checks of a result
};

/// Builds the context of a scene (distance field and FCL environment).
[[nodiscard]] PlanningContext makePlanningContext(const PlanningScene& scene, std::shared_ptr<const RobotBody> body,
                                                  double padding = 0.01, DistanceFieldOptions field = {});

/// Why `path` must not be executed (endpoints, limits, dense collision check), or "" when valid.
[[nodiscard]] std::string pathProblem(const CollisionChecker& checker, const std::vector<robot::JointVector>& path,
                                      const PlanRequest& request, double resolution);

/// Validates an optimiser's final `path`: on success it becomes the result's path (and any earlier
/// reason, e.g. a timeout, is dropped); otherwise the problem is appended to the reason.
void acceptIfValid(PlanResult& result, std::vector<robot::JointVector> path, const CollisionChecker& checker,
                   const PlanRequest& request, double resolution);

/// Threading: one plan() at a time per instance; distinct instances may plan concurrently.
class Planner {
 public:
  virtual ~Planner() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Plans and validates; a stop request ends early with `cancelled` set.
  [[nodiscard]] virtual PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) = 0;
};

/// "trajopt", "gpmp2", "chomp", "rrtconnect", "ranked" (optimisers only) or "ranked+rrt".
[[nodiscard]] std::unique_ptr<Planner> makePlanner(const std::string& name, const PlanningContext& context);
[[nodiscard]] const std::vector<std::string>& plannerNames();

}  // namespace pomeseg::planning
