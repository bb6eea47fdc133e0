/// @brief CollisionChecker: FCL checks of the Sawyer (and camera) against itself and the planning scene.
#pragma once

#include "engine/planning/planning_scene.h"
#include "engine/planning/robot_body.h"
#include "engine/robot/sawyer.h"

#include <memory>
#include <string>
#include <vector>

namespace pomeseg::planning {

struct CollisionReport {
  bool collision = false;
  std::string what;  ///< e.g. "right_l5 with the environment", "right_l6 with base"
};

/// The environment is built once (a dynamic AABB tree of FCL shapes: obstacles, floor, canopy
/// voxels) and shared by copies; each copy owns the robot's FCL objects.
///
/// Threading: copies may be used concurrently (one per thread: the environment is only read);
/// one instance is not thread-safe (queries move its robot objects).
class CollisionChecker {
 public:
  /// `padding` (m) inflates the robot's shapes: a safety margin against the map's noise.
  CollisionChecker(std::shared_ptr<const RobotBody> body, const PlanningScene& scene, double padding = 0.01);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker& other);
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  [[nodiscard]] bool inCollision(const robot::JointVector& q) const;
  [[nodiscard]] CollisionReport check(const robot::JointVector& q) const;
  /// Joint limits and collisions along the straight joint-space segment a → b, checked every
  /// `resolution` rad of the largest joint motion.
  [[nodiscard]] CollisionReport checkSegment(const robot::JointVector& a, const robot::JointVector& b,
                                             double resolution = 0.01) const;
  /// A whole path (limits at every waypoint, collisions densely between them).
  [[nodiscard]] CollisionReport checkPath(const std::vector<robot::JointVector>& path, double resolution = 0.01) const;

  [[nodiscard]] const RobotBody& body() const { return *body_; }
  [[nodiscard]] double padding() const { return padding_; }
  [[nodiscard]] std::size_t environmentObjects() const;

 private:
  struct Environment;
  struct RobotObjects;
  std::shared_ptr<const RobotBody> body_;
  std::shared_ptr<const Environment> environment_;
  std::unique_ptr<RobotObjects> robot_;
  double padding_;
};

}  // namespace pomeseg::planning
