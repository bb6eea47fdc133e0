/// @brief RankedPlanner: TrajOpt, GPMP2 and CHOMP in parallel, first valid result wins; RRT-Connect only if all three
/// fail.
#pragma once

#include "engine/planning/planner.h"

#include <memory>
#include <vector>

namespace pomeseg::planning {

/// Threading: plan() starts one std::jthread per optimiser and joins them before returning; the
/// losers are cancelled through their stop tokens as soon as a winner is known. One plan() at a
/// time per instance.
class RankedPlanner final : public Planner {
 public:
  /// `withRrt`: fall back to RRT-Connect (with what is left of the timeout, at least
  /// `rrtMinimumTimeout`) when every optimiser fails.
  RankedPlanner(const PlanningContext& context, bool withRrt, double rrtMinimumTimeout = 1.0);
  [[nodiscard]] std::string name() const override { return withRrt_ ? "ranked+rrt" : "ranked"; }
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) override;

 private:
  std::vector<std::unique_ptr<Planner>> optimisers_;
  std::unique_ptr<Planner> rrt_;
  bool withRrt_;
  double rrtMinimumTimeout_;
};

}  // namespace pomeseg::planning
