#include "engine/planning/viewpoint_planner.h"

#include "engine/planning/collision_free_ik.h"
#include "engine/robot/inverse_kinematics.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace pomeseg::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double percentile(std::vector<double> values, double p) {
  if (values.empty()) {
    return 0.0;
  }
  const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

std::optional<TrellisPlane> fitTrellisPlane(const core::PointCloud& cloud, const PlaneFitOptions& options) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  // A uniform subsample keeps RANSAC fast on full frames.
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / 40000);
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    const auto& p = cloud.points[i];
    if (p.allFinite()) {
      points->push_back({p.x(), p.y(), p.z()});
    }
  }
  if (points->size() < options.minInliers) {
    return std::nullopt;
  }
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PARALLEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(Eigen::Vector3f::UnitZ());  // the plane contains the vertical
  sac.setEpsAngle(options.maxTiltDeg * kDeg);
  sac.setDistanceThreshold(options.distanceThreshold);
  sac.setMaxIterations(options.maxIterations);
  sac.setInputCloud(points);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  sac.segment(inliers, coefficients);
  if (inliers.indices.size() < options.minInliers || coefficients.values.size() < 4) {
    return std::nullopt;
  }
  Eigen::Vector3d normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  if (normal.norm() < 1e-9) {
    return std::nullopt;
  }
  normal.z() = 0.0;  // vertical plane: a horizontal normal
  normal.normalize();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const int i : inliers.indices) {
    centroid += points->points[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  }
  centroid /= static_cast<double>(inliers.indices.size());
  if (normal.dot(-centroid) < 0.0) {
    normal = -normal;  // towards the robot (base origin)
  }
  TrellisPlane plane;
  plane.point = centroid;
  plane.normal = normal;
  plane.inliers = inliers.indices.size();
  // The row runs along normal × z; 0° when it is parallel to the arm's y axis.
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(normal).normalized();
  plane.vineAngleDeg = std::atan2(normal.y(), -normal.x()) / kDeg;
  std::vector<double> heights;
  std::vector<double> positions;
  for (const int i : inliers.indices) {
    const Eigen::Vector3d p = points->points[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    heights.push_back(p.z());
    positions.push_back((p - centroid).dot(along));
  }
  plane.extentZ = {percentile(heights, 0.05), percentile(heights, 0.95)};
  plane.extentAlong = {percentile(positions, 0.05), percentile(positions, 0.95)};
  return plane;
}

std::vector<ViewCandidate> viewCandidates(const TrellisPlane& plane, const ViewSphereOptions& options,
                                          const robot::SawyerModel& model, const robot::CameraMount& mount,
                                          const CollisionChecker& checker, const robot::JointVector& seed,
                                          const std::stop_token& stop) {
  const Eigen::Vector3d normal = plane.normal.normalized();
  // The middle of the patch on the canopy plane, at the requested height.
  const double z = std::clamp(options.centreZ, std::min(plane.extentZ.x(), plane.extentZ.y()),
                              std::max(plane.extentZ.x(), plane.extentZ.y()));
  Eigen::Vector3d middle = plane.point;
  middle.z() = z;
  const Eigen::Vector3d centre = middle - normal * (options.radius - options.standoff);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  const int count = std::max(1, options.candidates);
  const int cols = std::max(
      1, static_cast<int>(std::round(std::sqrt(count * options.azimuthDeg / std::max(1.0, options.elevationDeg)))));
  const int rows = std::max(1, (count + cols - 1) / cols);
  std::vector<ViewCandidate> out;
  const double heading = std::atan2(normal.y(), normal.x());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols && static_cast<int>(out.size()) < count; ++c) {
      if (stop.stop_requested()) {
        return out;
      }
      const double fa = cols == 1 ? 0.0 : -1.0 + 2.0 * (c + 0.5 + 0.8 * jitter(rng)) / cols;
      const double fe = rows == 1 ? 0.0 : -1.0 + 2.0 * (r + 0.5 + 0.8 * jitter(rng)) / rows;
      const double azimuth = heading + fa * options.azimuthDeg * kDeg;
      const double elevation = fe * options.elevationDeg * kDeg;
      const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                      std::sin(elevation));
      ViewCandidate v;
      const Eigen::Vector3d eye = centre + options.radius * direction;
      v.camera = core::lookAt(eye, centre, Eigen::Vector3d::UnitZ());
      const Eigen::Vector3d axis = (centre - eye).normalized();
      const double along = axis.dot(-normal);
      v.distance = along > 1e-6 ? (eye - middle).dot(normal) / along : std::numeric_limits<double>::infinity();
      // The roll about the optical axis is free: upright first, then upside down.
      robot::IkResult solution;
      for (const double roll : {0.0, std::numbers::pi}) {
        const core::Pose rolled = v.camera * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
        solution = collisionFreeIk(model, rolled, mount.handToCamera, checker, {seed}, 3,
                                   options.seed * 1000 + out.size(), stop);
        if (solution.success) {
          v.camera = rolled;
          break;
        }
      }
      if (!solution.success) {
        v.why = solution.reason;
      } else {
        v.joints = solution.q;
        v.reachable = true;
      }
      out.push_back(v);
    }
  }
  return out;
}

std::optional<ViewSelection> viewSelectionFromName(const std::string& name) {
  if (name == "farthest") {
    return ViewSelection::Farthest;
  }
  if (name == "information") {
    return ViewSelection::Information;
  }
  return std::nullopt;
}

const char* viewSelectionName(ViewSelection mode) {
  return mode == ViewSelection::Farthest ? "farthest" : "information";
}

const std::vector<ViewSelection>& viewSelections() {
  static const std::vector<ViewSelection> all{ViewSelection::Farthest, ViewSelection::Information};
  return all;
}

double poseDistance(const core::Pose& a, const core::Pose& b) {
  const double translation = (a.translation() - b.translation()).norm();
  const double cosine = std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0);
  return translation + 0.1 * std::acos(cosine);
}

namespace {

double farthestScore(const core::Pose& camera, const std::vector<core::Pose>& history) {
  double nearest = history.empty() ? 1.0 : std::numeric_limits<double>::infinity();
  for (const auto& h : history) {
    nearest = std::min(nearest, poseDistance(camera, h));
  }
  return nearest;
}

/// Interest weight visible from `camera`: a coarse z-buffer of the map decides occlusion.
double visibleInterest(const core::Pose& camera, const SelectionInput& input) {
  constexpr int kScale = 8;  // 640×480 → 80×60
  const core::CameraIntrinsics& k = input.intrinsics;
  const int w = std::max(1, k.width / kScale);
  const int h = std::max(1, k.height / kScale);
  const core::Pose worldToCamera = camera.inverse();
  const auto pixel = [&](const Eigen::Vector3d& pc, int& u, int& v) {
    if (pc.z() < input.minRange || pc.z() > input.maxRange) {
      return false;
    }
    const Eigen::Vector2d px = k.project(pc) / kScale;
    u = static_cast<int>(std::floor(px.x()));
    v = static_cast<int>(std::floor(px.y()));
    return u >= 0 && v >= 0 && u < w && v < h;
  };
  std::vector<float> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  if (input.map != nullptr) {
    for (const auto& p : input.map->points) {
      const Eigen::Vector3d pc = worldToCamera * p.cast<double>();
      int u = 0;
      int v = 0;
      if (pixel(pc, u, v)) {
        // Splat the point's footprint so that a sparse map still occludes what lies behind it.
        const int r = static_cast<int>(std::ceil(0.5 * input.occluderSize * k.fx / pc.z() / kScale - 0.5));
        for (int dv = -r; dv <= r; ++dv) {
          for (int du = -r; du <= r; ++du) {
            const int uu = u + du;
            const int vv = v + dv;
            if (uu >= 0 && vv >= 0 && uu < w && vv < h) {
              float& d = depth[static_cast<std::size_t>(vv) * w + uu];
              d = std::min(d, static_cast<float>(pc.z()));
            }
          }
        }
      }
    }
  }
  double total = 0.0;
  const Eigen::Vector3f eye = camera.translation().cast<float>();
  for (const auto& p : input.interest) {
    const Eigen::Vector3d pc = worldToCamera * p.position.cast<double>();
    int u = 0;
    int v = 0;
    if (!pixel(pc, u, v)) {
      continue;
    }
    if (p.normal.squaredNorm() > 0.0F && p.normal.dot(eye - p.position) <= 0.0F) {
      continue;  // faces away
    }
    if (pc.z() > depth[static_cast<std::size_t>(v) * w + u] + 0.03) {
      continue;  // behind something the map has seen
    }
    total += p.weight;
  }
  return total;
}

}  // namespace

std::optional<std::size_t> selectView(std::vector<ViewCandidate>& candidates, ViewSelection mode,
                                      const SelectionInput& input) {
  std::optional<std::size_t> best;
  std::vector<double> far(candidates.size(), 0.0);
  double farMax = 1e-9;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].reachable) {
      far[i] = farthestScore(candidates[i].camera, input.history);
      farMax = std::max(farMax, far[i]);
    }
  }
  std::vector<double> info(candidates.size(), 0.0);
  double infoMax = 1e-9;
  if (mode == ViewSelection::Information) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].reachable) {
        info[i] = visibleInterest(candidates[i].camera, input);
        infoMax = std::max(infoMax, info[i]);
      }
    }
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    auto& c = candidates[i];
    if (!c.reachable) {
      c.score = 0.0;
      continue;
    }
    c.score = mode == ViewSelection::Farthest
                  ? far[i]
                  : (1.0 - input.explorationWeight) * info[i] / infoMax + input.explorationWeight * far[i] / farMax;
    if (!best || c.score > candidates[*best].score) {
      best = i;
    }
  }
  return best;
}

}  // namespace pomeseg::planning
