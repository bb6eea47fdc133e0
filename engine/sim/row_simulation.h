/// @brief simulateRowSession: a camera on a vehicle or tripod looking at the row from a set distance (no arm) — the
/// 1–2 m setting of orchard rigs with RealSense D4xx or Azure Kinect cameras.
#pragma once

#include "engine/sim/session_simulation.h"

namespace pomeseg::sim {

/// Where the row rig's cameras stand.
struct RowRig {
  double standoff = 1.4;  ///< m from the canopy front to the camera
  double spreadY = 0.3;   ///< m: views are spread ±spreadY along the row ...
  double spreadZ = 0.1;   ///< ... and ±spreadZ in height, all aimed at the canopy's middle
};

/// Renders `options.views` views of the scene from `rig` (one view: straight at the middle of the patch). The rig is
/// placed against the scene's true canopy front (sim::trueAim: a vehicle driving along a row at a set distance knows
/// it); the reported poses carry options.fkError (odometry and mounting error per view). `options.intrinsics` and
/// `options.noise` are the camera's (sim::simulatedCamera). The views' joints are zero and their moves empty.
[[nodiscard]] SimulatedSession simulateRowSession(const SceneSpec& spec, const SimulationOptions& options,
                                                  const RowRig& rig, const core::Progress& progress = {},
                                                  const std::stop_token& stop = {});

}  // namespace pomeseg::sim
