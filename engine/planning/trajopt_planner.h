/// @brief TrajOptPlanner: sequential convex optimisation with a trust region and hinge collision penalties (Schulman et
/// al.).
#pragma once

#include "engine/planning/planner.h"

namespace pomeseg::planning {

struct TrajOptOptions {
  int steps = 20;  ///< waypoints including both ends
  double collisionCoefficient = 20.0;
  double safeDistance = 0.05;         ///< m: d_safe of the hinge |d_safe − sd|⁺
  double linearisationMargin = 0.08;  ///< m beyond d_safe within which a sphere's distance is linearised
  double initialTrustRegion = 0.1;    ///< rad
  double initialPenalty = 10.0;       ///< μ₀
  int penaltyIncreases = 5;
  int maxIterations = 50;  ///< per penalty round
  double improveRatioThreshold = 0.25;
  double minTrustRegion = 1e-4;
  double minApproxImprovement = 1e-4;
};

/// Threading: see Planner.
class TrajOptPlanner final : public Planner {
 public:
  TrajOptPlanner(PlanningContext context, TrajOptOptions options = {});
  [[nodiscard]] std::string name() const override { return "trajopt"; }
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) override;

 private:
  PlanningContext context_;
  CollisionChecker checker_;
  TrajOptOptions options_;
};

}  // namespace pomeseg::planning
