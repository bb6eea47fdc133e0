/// @brief planningSceneOf: the planner's obstacles for a simulated orchard (trellis structure, floor, wall, and
/// optionally the true canopy).
#pragma once

#include "engine/planning/planning_scene.h"
#include "engine/sim/scene.h"

namespace pomeseg::simrig {

struct PlanningSceneOptions {
  /// Voxelise the scene's leaves, branches and apples (the canopy as a complete map would show
  /// it). Off: only the trellis posts and wires, the floor and the wall — the canopy then comes
  /// from the scan's map (PlanningScene::addCanopy).
  bool trueCanopy = true;
  double canopyVoxel = 0.03;
  double sampleSpacing = 0.01;  ///< m between surface samples of the canopy shapes
};

/// Posts and wires become capsules, the ground the floor, the far wall a box.
/// Threading: pure function.
[[nodiscard]] planning::PlanningScene planningSceneOf(const sim::Scene& scene,
                                                      const PlanningSceneOptions& options = {});

}  // namespace pomeseg::simrig
