/// @brief ContactCheck: every executed trajectory of the simulated arm checked against the true scene — fixed
/// obstacles (posts, wires, floor, wall) and the canopy (leaves, branches, fruit) the planner never fully knows.
#pragma once

#include "engine/planning/planning_scene.h"
#include "engine/robot/joint_trajectory.h"
#include "engine/sim/scene.h"

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace pomeseg::planning {
class CollisionChecker;
}

namespace pomeseg::simrig {

/// What the executed moves touched so far.
struct ContactCounts {
  std::size_t moves = 0;                  ///< trajectories checked
  std::size_t fixedContacts = 0;          ///< moves that touched a post, wire, the floor or the wall (a planning bug)
  std::size_t canopyContacts = 0;         ///< moves that touched the canopy only (unmapped leaves and branches)
  std::vector<std::string> descriptions;  ///< "move 3: right_l5 with the environment (canopy)"
};

/// Threading: check() and counts() may be called from any thread (a mutex guards the checkers and the counts).
class ContactCheck {
 public:
  explicit ContactCheck(const sim::Scene& scene);
  ~ContactCheck();
  ContactCheck(const ContactCheck&) = delete;
  ContactCheck& operator=(const ContactCheck&) = delete;

  /// Checks the trajectory's path (densely between its points, no padding) and counts a contact at most once per
  /// move: with the fixed obstacles first, else with the canopy.
  void check(const robot::JointTrajectory& trajectory);
  [[nodiscard]] ContactCounts counts() const;

 private:
  mutable std::mutex mutex_;
  std::unique_ptr<planning::CollisionChecker> fixed_;
  std::unique_ptr<planning::CollisionChecker> withCanopy_;
  ContactCounts counts_;
};

}  // namespace pomeseg::simrig
