#include "engine/planning/rrt_connect_planner.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <mutex>

namespace pomeseg::planning {
namespace {

void silenceOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

robot::JointVector toJoints(const ompl::base::State* state) {
  const auto* values = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  robot::JointVector q;
  for (int j = 0; j < robot::kJoints; ++j) {
    q[j] = values[j];
  }
  return q;
}

}  // namespace

RrtConnectPlanner::RrtConnectPlanner(PlanningContext context, RrtConnectOptions options)
    : context_(std::move(context)), checker_(*context_.checker), options_(options) {
  silenceOmpl();
}

PlanResult RrtConnectPlanner::plan(const PlanRequest& request, const std::stop_token& stop) {
  const auto started = std::chrono::steady_clock::now();
  PlanResult result;
  result.planner = name();
  if (options_.seed != 0) {
    ompl::RNG::setSeed(options_.seed);
  }
  const auto& model = context_.body->model();
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(robot::kJoints);
  ompl::base::RealVectorBounds bounds(robot::kJoints);
  for (int j = 0; j < robot::kJoints; ++j) {
    bounds.setLow(j, model.lowerLimits()[j]);
    bounds.setHigh(j, model.upperLimits()[j]);
  }
  space->setBounds(bounds);
  ompl::geometric::SimpleSetup setup(space);
  setup.setStateValidityChecker([this](const ompl::base::State* s) { return !checker_.inCollision(toJoints(s)); });
  setup.getSpaceInformation()->setStateValidityCheckingResolution(options_.checkResolution / space->getMaximumExtent());
  auto planner = std::make_shared<ompl::geometric::RRTConnect>(setup.getSpaceInformation());
  if (options_.range > 0.0) {
    planner->setRange(options_.range);
  }
  setup.setPlanner(planner);
  ompl::base::ScopedState<> start(space);
  ompl::base::ScopedState<> goal(space);
  for (int j = 0; j < robot::kJoints; ++j) {
    start[static_cast<unsigned>(j)] = request.start[j];
    goal[static_cast<unsigned>(j)] = request.goal[j];
  }
  setup.setStartAndGoalStates(start, goal);
  const auto deadline = started + std::chrono::duration<double>(request.timeout);
  const ompl::base::PlannerTerminationCondition condition(
      [&] { return stop.stop_requested() || std::chrono::steady_clock::now() >= deadline; });
  // OMPL checks motions at checkResolution, the motion service validates finer: a path that grazes an obstacle
  // between OMPL's checks is thrown away and the search starts again while the budget lasts.
  std::string lastProblem;
  while (true) {
    const ompl::base::PlannerStatus status = setup.solve(condition);
    if (status == ompl::base::PlannerStatus::EXACT_SOLUTION) {
      if (options_.simplify) {
        setup.simplifySolution(ompl::base::PlannerTerminationCondition([&] {
          return stop.stop_requested() || std::chrono::steady_clock::now() >= deadline + std::chrono::milliseconds(200);
        }));
      }
      result.path.clear();
      for (const auto* s : setup.getSolutionPath().getStates()) {
        result.path.push_back(toJoints(s));
      }
      result.path.front() = request.start;
      result.path.back() = request.goal;
      lastProblem = pathProblem(checker_, result.path, request, context_.validationResolution);
      if (lastProblem.empty()) {
        result.success = true;
        break;
      }
      if (!condition()) {
        setup.clear();  // the same start and goal, a fresh search
        continue;
      }
      result.reason = lastProblem;
    } else if (stop.stop_requested()) {
      result.cancelled = true;
      result.reason = "cancelled";
    } else {
      result.reason = "no path found within " + std::to_string(request.timeout) + " s (" + status.asString() + ")" +
                      (lastProblem.empty() ? "" : "; the last path found failed validation: " + lastProblem);
    }
    break;
  }
  if (!result.success) {
    result.path.clear();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace pomeseg::planning
