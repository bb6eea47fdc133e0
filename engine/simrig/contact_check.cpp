#include "engine/simrig/contact_check.h"

#include "engine/planning/collision_checker.h"
#include "engine/planning/robot_body.h"
#include "engine/simrig/planning_scene_builder.h"

namespace pomeseg::simrig {

ContactCheck::ContactCheck(const sim::Scene& scene) {
  const auto body = std::make_shared<const planning::RobotBody>();
  fixed_ = std::make_unique<planning::CollisionChecker>(body, planningSceneOf(scene, {.trueCanopy = false}), 0.0);
  withCanopy_ = std::make_unique<planning::CollisionChecker>(body, planningSceneOf(scene, {.trueCanopy = true}), 0.0);
}

ContactCheck::~ContactCheck() = default;

void ContactCheck::check(const robot::JointTrajectory& trajectory) {
  std::vector<robot::JointVector> path;
  path.reserve(trajectory.points.size());
  for (const auto& p : trajectory.points) {
    path.push_back(p.positions);
  }
  const std::lock_guard lock(mutex_);
  ++counts_.moves;
  if (path.empty()) {
    return;
  }
  const std::string move = "move " + std::to_string(counts_.moves);
  if (const auto r = fixed_->checkPath(path); r.collision) {
    ++counts_.fixedContacts;
    counts_.descriptions.push_back(move + ": " + r.what + " (fixed obstacles)");
  } else if (const auto c = withCanopy_->checkPath(path); c.collision) {
    ++counts_.canopyContacts;
    counts_.descriptions.push_back(move + ": " + c.what + " (canopy)");
  }
}

ContactCounts ContactCheck::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace pomeseg::simrig
