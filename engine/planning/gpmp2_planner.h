/// @brief Gpmp2Planner: Gaussian-process motion planning (Mukadam et al.): constant-velocity GP prior and obstacle
/// hinge factors, solved by Levenberg–Marquardt.
#pragma once

#include "engine/planning/planner.h"

namespace pomeseg::planning {

struct Gpmp2Options {
  int supportIntervals = 10;  ///< total_step: support states are 0..N
  double totalTime = 2.0;     ///< s of the prior's time axis
  int interpolation = 4;      ///< obstacle checks between support states (obs_check_inter)
  double epsilon = 0.1;       ///< m: hinge starts this far from obstacles
  double obstacleSigma = 0.02;
  double qc = 1.0;           ///< the prior's power spectral density (Qc = qc·I)
  double limitSigma = 0.01;  ///< joint-limit hinge factors
  int maxIterations = 50;
  double relativeThreshold = 1e-3;
};

/// Threading: see Planner.
class Gpmp2Planner final : public Planner {
 public:
  Gpmp2Planner(PlanningContext context, Gpmp2Options options = {});
  [[nodiscard]] std::string name() const override { return "gpmp2"; }
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const std::stop_token& stop = {}) override;

 private:
  PlanningContext context_;
  CollisionChecker checker_;
  Gpmp2Options options_;
};

}  // namespace pomeseg::planning
