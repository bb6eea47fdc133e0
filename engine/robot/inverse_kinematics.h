/// @brief Numerical inverse kinematics for a 6-D tool (camera) pose on the 7-DOF Sawyer.
#pragma once

#include "engine/robot/kinematics.h"
#include "engine/robot/sawyer.h"

#include <Eigen/Geometry>

#include <optional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::robot {

struct IkOptions {
  double positionTolerance = 1e-4;     ///< m
  double orientationTolerance = 1e-3;  ///< rad
  int maxIterations = 300;             ///< per seed
  int randomSeeds = 12;                ///< extra random seeds after the given ones and neutral
  std::uint64_t rngSeed = 1;
  double limitMargin = 0.02;  ///< rad kept from every joint limit
  double damping = 0.05;      ///< Levenberg-Marquardt damping (grows when a step fails)
  /// Weight of the null-space pull toward the first seed's posture (the 7th joint's redundancy).
  double nullSpaceGain = 0.1;
};

struct IkResult {
  bool success = false;
  JointVector q = JointVector::Zero();
  double positionError = 0.0;     ///< m, of the best attempt
  double orientationError = 0.0;  ///< rad
  int seedsTried = 0;
  std::string reason;  ///< why it failed (empty on success)
};

/// Solves for joints putting the frame `handToTool` (e.g. the camera mount) at `target` in `base`.
/// Tries `seeds` first (e.g. the current joints), then neutral, then random seeds; among the
/// converged solutions returns the one nearest to the first seed, so consecutive views move the
/// arm little. Solutions respect joint limits with `limitMargin`.
///
/// Threading: pure function; safe to call from several threads.
[[nodiscard]] IkResult solveIk(const SawyerModel& model, const Eigen::Isometry3d& target,
                               const Eigen::Isometry3d& handToTool, const std::vector<JointVector>& seeds,
                               const IkOptions& options = {}, const std::stop_token& stop = {});

}  // namespace pomeseg::robot
