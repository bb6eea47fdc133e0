#include "engine/sim/row_simulation.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/sim/trellis_generator.h"
#include "engine/sim/visibility.h"

#include <cmath>

namespace pomeseg::sim {

SimulatedSession simulateRowSession(const SceneSpec& spec, const SimulationOptions& options, const RowRig& rig,
                                    const core::Progress& progress, const std::stop_token& stop) {
  if (options.views < 1 || options.views > 200) {
    throw core::InputError("--views", "must be 1..200, got " + std::to_string(options.views));
  }
  if (!(rig.standoff > 0.05) || !std::isfinite(rig.standoff)) {
    throw core::InputError("--standoff", "must be a positive distance (m)");
  }
  SimulatedSession result;
  result.spec = spec;
  result.options = options;
  progress.report(0.0, "generating the scene");
  auto scene = std::make_shared<const Scene>(generateScene(spec, options.seed));
  result.scene = scene;
  const Sr300Simulator camera(scene, options.intrinsics, options.noise, options.light);
  const ScanAim aim = trueAim(spec);
  const double z = options.pattern.centreZ;
  const Eigen::Vector3d target(aim.canopyX + 0.05, aim.centreY, z);
  // A row of views: evenly along y (and up and down a little when there are many), all looking at the target.
  const int n = options.views;
  const int rows = n >= 6 ? 2 : 1;
  const int perRow = (n + rows - 1) / rows;
  std::vector<core::Pose> cameras;
  for (int i = 0; i < n; ++i) {
    core::throwIfStopRequested(stop);
    progress.report(0.05 + 0.85 * i / n, "view " + std::to_string(i + 1) + " of " + std::to_string(n));
    const int row = i / perRow;
    const int inRow = std::min(perRow, n - row * perRow);
    const int k = i % perRow;
    const double fy = inRow == 1 ? 0.0 : -1.0 + 2.0 * k / (inRow - 1);
    const double fz = rows == 1 ? 0.0 : (row == 0 ? 1.0 : -1.0);
    const Eigen::Vector3d eye(aim.canopyX - rig.standoff, aim.centreY + fy * rig.spreadY, z + fz * rig.spreadZ);
    SimulatedView view;
    view.index = i;
    view.stamp = 1.0 * i;
    view.truePose = core::lookAt(eye, target, Eigen::Vector3d::UnitZ());
    view.reportedPose = reportedPose(view.truePose, options.fkError, static_cast<std::uint64_t>(i));
    view.frame = camera.render(view.truePose, core::mix64(options.seed ^ (0x5A17ULL + i)), options.threads);
    cameras.push_back(view.truePose);
    result.views.push_back(std::move(view));
  }
  progress.report(0.92, "computing apple visibility");
  result.visibleFractions = appleVisibleFractions(camera.caster(), options.intrinsics, cameras, options.noise.minRange,
                                                  options.noise.maxRange);
  progress.report(1.0, "done");
  return result;
}

}  // namespace pomeseg::sim
