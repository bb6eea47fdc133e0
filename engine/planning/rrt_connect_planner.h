/// @brief RrtConnectPlanner: OMPL's bi-directional RRT (RRT-Connect) with path simplification, the last resort.
#pragma once

#include "engine/planning/planner.h"

namespace pomeseg::planning {

struct RrtConnectOptions {
  double range = 0.0;             ///< rad; 0 = OMPL's default (0.2 × the space's extent)
  double checkResolution = 0.01;  ///< rad between state checks along a motion
  bool simplify = true;
  std::uint64_t seed = 0;  ///< 0: OMPL's own seeding
};

/// Threading: see Planner.
class RrtConnectPlanner final : public Planner {
 public:
  RrtConnectPlanner(PlanningContext context, RrtConnectOptions options = {});
  [[nodiscard]] std::string name() const override { return "rrtconnect"; }
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) override;

 private:
  PlanningContext context_;
  CollisionChecker checker_;
  RrtConnectOptions options_;
};

}  // namespace pomeseg::planning
