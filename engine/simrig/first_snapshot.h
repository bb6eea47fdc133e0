/// @brief simulateSession as a real fixed-pattern scan runs it: the views are aimed from a first snapshot of the row,
/// not from the scene's true trellis position.
#pragma once

#include "engine/core/progress.h"
#include "engine/sim/scan_poses.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"

#include <stop_token>

namespace pomeseg::simrig {

/// The aim a real scan would have: the simulated Sawyer goes from neutral to robot::startViewFacingTheRow(), the
/// simulated SR300 renders the scene there (with the options' noise), the frame is back-projected at the pose the arm
/// *reports* (with its FK error), and the trellis plane fitted to it (RANSAC, as the active scan) gives the canopy's
/// front and the row's middle. Throws core::InputError when the arm cannot reach the start view or no plane is found.
[[nodiscard]] sim::ScanAim aimFromFirstSnapshot(const sim::SceneSpec& spec, const sim::SimulationOptions& options,
                                                const std::stop_token& stop = {});

/// sim::simulateSession with `options.aim` estimated by aimFromFirstSnapshot (when it is not set already).
[[nodiscard]] sim::SimulatedSession simulateAimedSession(const sim::SceneSpec& spec, sim::SimulationOptions options,
                                                         const core::Progress& progress = {},
                                                         const std::stop_token& stop = {});

}  // namespace pomeseg::simrig
