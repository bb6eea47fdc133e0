#include "engine/sim/scan_poses.h"

#include "engine/core/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace pomeseg::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// (azimuth, elevation) fractions in [-1, 1] for n views: a near-square grid in snake order.
std::vector<std::pair<double, double>> gridFractions(int n) {
  std::vector<std::pair<double, double>> cells;
  if (n == 1) {
    cells.emplace_back(0.0, 0.0);
    return cells;
  }
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n) * 1.3)));
  const int rows = static_cast<int>(std::ceil(static_cast<double>(n) / cols));
  for (int r = 0; r < rows; ++r) {
    const int inRow = std::min(cols, n - r * cols);
    for (int k = 0; k < inRow; ++k) {
      const int c = (r % 2 == 0) ? k : inRow - 1 - k;
      const double a = inRow == 1 ? 0.0 : -1.0 + 2.0 * c / (inRow - 1);
      const double e = rows == 1 ? 0.0 : 1.0 - 2.0 * r / (rows - 1);
      cells.emplace_back(a, e);
    }
  }
  return cells;
}

}  // namespace

ScanAim trueAim(const SceneSpec& scene) {
  return {scene.planeX - 0.08, scene.centreY};
}

std::vector<ScanView> planScanViews(const ScanAim& aim, const ScanPattern& pattern, int views,
                                    const robot::SawyerModel& model, const robot::CameraMount& mount,
                                    const robot::JointVector& start, std::vector<std::string>& warnings,
                                    const std::stop_token& stop) {
  if (views < 1 || views > 200) {
    throw core::InputError("--views", "must be 1..200, got " + std::to_string(views));
  }
  const Eigen::Vector3d centre(aim.canopyX - pattern.standoff + pattern.radius, aim.centreY, pattern.centreZ);
  std::vector<ScanView> result;
  robot::JointVector seed = start;
  const auto cells = gridFractions(views);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    bool reached = false;
    for (double shrink = 1.0; shrink > 0.05 && !reached; shrink -= 0.2) {
      if (stop.stop_requested()) {
        throw core::InputError("simulation", "cancelled");
      }
      const double azimuth = cells[i].first * pattern.azimuthDeg * kDeg * shrink;
      const double elevation = cells[i].second * pattern.elevationDeg * kDeg * shrink;
      // Direction from the centre back towards the robot (-x), turned by azimuth and elevation.
      const Eigen::Vector3d direction(-std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                      std::sin(elevation));
      const Eigen::Vector3d eye = centre + pattern.radius * direction;
      core::Pose camera = core::lookAt(eye, centre, Eigen::Vector3d::UnitZ());
      const double roll = pattern.rollDeg * kDeg * std::sin(2.4 * static_cast<double>(i) + 0.5);
      camera.linear() = camera.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      robot::IkOptions options;
      options.rngSeed = 1000 + i;
      const robot::IkResult ik = robot::solveIk(model, camera, mount.handToCamera, {seed}, options, stop);
      if (ik.success) {
        result.push_back({camera, ik.q});
        seed = ik.q;
        reached = true;
      } else if (shrink > 0.9) {
        warnings.push_back("view " + std::to_string(i) + " is out of reach; pulled towards the middle of the patch");
      }
    }
    if (!reached) {
      warnings.push_back("view " + std::to_string(i) + " has no reachable pose; skipped");
    }
  }
  if (static_cast<int>(result.size()) < views) {
    throw core::InputError("--views", "only " + std::to_string(result.size()) + " of " + std::to_string(views) +
                                          " scan views are reachable by the arm for this scene");
  }
  return result;
}

}  // namespace pomeseg::sim
