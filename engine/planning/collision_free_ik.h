/// @brief collisionFreeIk: inverse kinematics for a camera pose whose posture is also collision-free (retries other
/// seeds).
#pragma once

#include "engine/planning/collision_checker.h"
#include "engine/robot/inverse_kinematics.h"

#include <stop_token>
#include <vector>

namespace pomeseg::planning {

/// Solves from `seeds` first; while the solution collides (with the scene or the robot itself),
/// retries with other random seeds, up to `attempts` solves. The reason names the last problem.
/// Threading: `checker` must not be used concurrently.
[[nodiscard]] robot::IkResult collisionFreeIk(const robot::SawyerModel& model, const Eigen::Isometry3d& target,
                                              const Eigen::Isometry3d& handToTool, const CollisionChecker& checker,
                                              const std::vector<robot::JointVector>& seeds, int attempts = 6,
                                              std::uint64_t rngSeed = 1, const std::stop_token& stop = {});

}  // namespace pomeseg::planning
