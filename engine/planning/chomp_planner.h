/// @brief ChompPlanner: covariant functional-gradient trajectory optimisation (Zucker et al. 2013), as MoveIt's CHOMP.
#pragma once

#include "engine/planning/planner.h"

namespace pomeseg::planning {

struct ChompOptions {
  int waypoints = 30;  ///< free waypoints between start and goal
  int maxIterations = 200;
  int iterationsAfterCollisionFree = 5;
  double smoothnessWeight = 0.1;  ///< pull towards the smoothest (straight) trajectory per iteration
  double obstacleWeight = 1.0;
  double learningRate = 0.5;
  double jointUpdateLimit = 0.1;  ///< rad per iteration and joint
  double clearance = 0.08;        ///< m: the obstacle potential's ε
};

/// Threading: see Planner.
class ChompPlanner final : public Planner {
 public:
  ChompPlanner(PlanningContext context, ChompOptions options = {});
  [[nodiscard]] std::string name() const override { return "chomp"; }
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) override;

 private:
  PlanningContext context_;
  CollisionChecker checker_;
  ChompOptions options_;
};

}  // namespace pomeseg::planning
