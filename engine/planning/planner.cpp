#include "engine/planning/planner.h"

#include "engine/core/error.h"
#include "engine/planning/chomp_planner.h"
#include "engine/planning/gpmp2_planner.h"
#include "engine/planning/ranked_planner.h"
#include "engine/planning/rrt_connect_planner.h"
#include "engine/planning/trajopt_planner.h"

#include <sstream>

namespace pomeseg::planning {

PlanningContext makePlanningContext(const PlanningScene& scene, std::shared_ptr<const RobotBody> body, double padding,
                                    DistanceFieldOptions field) {
  PlanningContext context;
  context.body = std::move(body);
  context.field = std::make_shared<const DistanceField>(scene, std::move(field));
  context.checker = std::make_shared<const CollisionChecker>(context.body, scene, padding);
  return context;
}

std::string pathProblem(const CollisionChecker& checker, const std::vector<robot::JointVector>& path,
                        const PlanRequest& request, double resolution) {
  if (path.size() < 2) {
    return "the path has fewer than two waypoints";
  }
  for (const auto& q : path) {
    if (!q.allFinite()) {
      return "the path has a non-finite joint value";
    }
  }
  if ((path.front() - request.start).cwiseAbs().maxCoeff() > 1e-6 ||
      (path.back() - request.goal).cwiseAbs().maxCoeff() > 1e-6) {
    return "the path does not join the start and the goal";
  }
  const CollisionReport report = checker.checkPath(path, resolution);
  return report.collision ? report.what : std::string();
}

void acceptIfValid(PlanResult& result, std::vector<robot::JointVector> path, const CollisionChecker& checker,
                   const PlanRequest& request, double resolution) {
  const std::string problem = pathProblem(checker, path, request, resolution);
  if (problem.empty()) {
    result.success = true;
    result.path = std::move(path);
    result.reason.clear();
  } else {
    result.reason = result.reason.empty() ? problem : result.reason + "; " + problem;
  }
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const PlanningContext& context) {
  if (name == "trajopt") {
    return std::make_unique<TrajOptPlanner>(context);
  }
  if (name == "gpmp2") {
    return std::make_unique<Gpmp2Planner>(context);
  }
  if (name == "chomp") {
    return std::make_unique<ChompPlanner>(context);
  }
  if (name == "rrtconnect") {
    return std::make_unique<RrtConnectPlanner>(context);
  }
  if (name == "ranked") {
    return std::make_unique<RankedPlanner>(context, false);
  }
  if (name == "ranked+rrt") {
    return std::make_unique<RankedPlanner>(context, true);
  }
  std::ostringstream known;
  for (const auto& n : plannerNames()) {
    known << (known.tellp() > 0 ? ", " : "") << n;
  }
  throw core::InputError("planner", "unknown planner '" + name + "' (known: " + known.str() + ")");
}

}  // namespace pomeseg::planning
