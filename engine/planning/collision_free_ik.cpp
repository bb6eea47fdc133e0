#include "engine/planning/collision_free_ik.h"

namespace pomeseg::planning {

robot::IkResult collisionFreeIk(const robot::SawyerModel& model, const Eigen::Isometry3d& target,
                                const Eigen::Isometry3d& handToTool, const CollisionChecker& checker,
                                const std::vector<robot::JointVector>& seeds, int attempts, std::uint64_t rngSeed,
                                const std::stop_token& stop) {
  robot::IkResult last;
  std::vector<robot::JointVector> tried = seeds;
  for (int attempt = 0; attempt < attempts && !stop.stop_requested(); ++attempt) {
    robot::IkOptions options;
    options.rngSeed = rngSeed * 7777 + static_cast<std::uint64_t>(attempt);
    options.randomSeeds = attempt == 0 ? 6 : 12;
    // After the first attempt, leave the caller's seeds out: their basin gave a colliding posture.
    const std::vector<robot::JointVector> useSeeds = attempt == 0 ? tried : std::vector<robot::JointVector>{};
    last = robot::solveIk(model, target, handToTool, useSeeds, options, stop);
    if (!last.success) {
      if (attempt == 0) {
        continue;
      }
      return last;
    }
    if (const CollisionReport r = checker.check(last.q); r.collision) {
      last.success = false;
      last.reason = "every solution found is in collision (" + r.what + ")";
      continue;
    }
    return last;
  }
  return last;
}

}  // namespace pomeseg::planning
