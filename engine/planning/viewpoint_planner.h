/// @brief Next-best-view selection: the trellis plane by RANSAC, candidate camera poses on a sphere patch, and the
/// farthest / information selection rules.
#pragma once

#include "engine/core/intrinsics.h"
#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"
#include "engine/planning/collision_checker.h"
#include "engine/robot/kinematics.h"

#include <optional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::planning {

/// The trellis (canopy) plane fitted to a snapshot: a vertical plane facing the robot.
struct TrellisPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< centroid of the inliers
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitX();  ///< unit, horizontal, towards the robot
  double vineAngleDeg = 0.0;  ///< the row's direction relative to the arm's y axis (0: square to the arm)
  std::size_t inliers = 0;
  Eigen::Vector2d extentZ{0.0, 0.0};      ///< inlier heights (5th, 95th percentile)
  Eigen::Vector2d extentAlong{0.0, 0.0};  ///< inlier positions along the row (5th, 95th percentile)
};

struct PlaneFitOptions {
  double distanceThreshold = 0.06;  ///< m: the canopy is a slab, not a sheet
  double maxTiltDeg = 25.0;         ///< the plane must be this close to vertical
  int maxIterations = 500;
  std::size_t minInliers = 200;
};

/// RANSAC (PCL, plane parallel to z) on the points of a snapshot; nullopt when no vertical plane
/// with enough inliers exists (nothing in front of the camera, a floor-only view).
[[nodiscard]] std::optional<TrellisPlane> fitTrellisPlane(const core::PointCloud& cloud,
                                                          const PlaneFitOptions& options = {});

/// Where candidates lie: a sphere patch around a centre behind the trellis; at the patch's
/// middle the camera is `standoff` in front of the canopy, looking at the centre.
struct ViewSphereOptions {
  double standoff = 0.45;      ///< m to the canopy plane (SR300: 0.2–1.5 m)
  double radius = 1.1;         ///< m
  double azimuthDeg = 30.0;    ///< half-range about the plane normal
  double elevationDeg = 25.0;  ///< half-range
  double centreZ = 0.35;       ///< m: height of the patch's middle (clamped into the canopy's extent)
  int candidates = 60;         ///< poses sampled on the patch
  std::uint64_t seed = 1;
};

struct ViewCandidate {
  core::Pose camera = core::Pose::Identity();
  robot::JointVector joints = robot::JointVector::Zero();
  bool reachable = false;
  std::string why;        ///< why not reachable (IK, limits, collision)
  double distance = 0.0;  ///< m, camera to the canopy plane along the optical axis
  double score = 0.0;     ///< of the last selection
};

/// Candidates on the patch (a jittered grid over azimuth × elevation), each checked by IK from
/// `seed` (joint limits) and the collision checker. Threading: pure apart from `checker`, which
/// must not be used concurrently.
[[nodiscard]] std::vector<ViewCandidate> viewCandidates(const TrellisPlane& plane, const ViewSphereOptions& options,
                                                        const robot::SawyerModel& model,
                                                        const robot::CameraMount& mount,
                                                        const CollisionChecker& checker, const robot::JointVector& seed,
                                                        const std::stop_token& stop = {});

/// A point the next view should see, with how much seeing it is worth (e.g. association entropy
/// of its part, or the surface uncertainty of an apple's unseen side).
struct InterestPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< zero when unknown (then visible from any side)
  float weight = 0.0F;
};

enum class ViewSelection { Farthest, Information };
[[nodiscard]] std::optional<ViewSelection> viewSelectionFromName(const std::string& name);
[[nodiscard]] const char* viewSelectionName(ViewSelection mode);
/// Every rule, in the order menus list them.
[[nodiscard]] const std::vector<ViewSelection>& viewSelections();

struct SelectionInput {
  std::vector<core::Pose> history;        ///< past camera poses
  const core::PointCloud* map = nullptr;  ///< occluders (information mode)
  std::vector<InterestPoint> interest;    ///< information mode
  core::CameraIntrinsics intrinsics = core::sr300Intrinsics();
  double minRange = 0.2;
  double maxRange = 1.5;
  double explorationWeight = 0.1;  ///< information mode: share of the score from distance to history
  double occluderSize = 0.012;     ///< m: each map point hides a square this wide (the map's spacing)
};

/// Index of the chosen reachable candidate (scores filled in), or nullopt when none is reachable.
/// Farthest: the largest distance (position, plus 0.1 m per radian of viewing direction) to the
/// nearest past pose. Information: the interest weight visible from the candidate — inside the
/// frustum and range, facing it, and not hidden behind map points (a coarse z-buffer) — plus
/// `explorationWeight` × the normalised farthest score.
[[nodiscard]] std::optional<std::size_t> selectView(std::vector<ViewCandidate>& candidates, ViewSelection mode,
                                                    const SelectionInput& input);

/// The farthest-rule distance between two camera poses.
[[nodiscard]] double poseDistance(const core::Pose& a, const core::Pose& b);

}  // namespace pomeseg::planning
