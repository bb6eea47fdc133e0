// Shared scene for the planning tests: the trellis-demo orchard with its true canopy.
#pragma once

#include "engine/io/data_paths.h"
#include "engine/planning/planner.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "engine/simrig/planning_scene_builder.h"

#include <memory>

namespace pomeseg::planning::test {

struct DemoPlanning {
  sim::Scene scene;
  PlanningScene planningScene;
  std::shared_ptr<const RobotBody> body = std::make_shared<const RobotBody>();
  PlanningContext context;
};

inline const DemoPlanning& demoPlanning() {
  static const DemoPlanning demo = [] {
    DemoPlanning d;
    const sim::SceneSpec spec = sim::loadPreset("trellis-demo", io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
    d.scene = sim::generateScene(spec, 1);
    d.planningScene = simrig::planningSceneOf(d.scene);
    d.context = makePlanningContext(d.planningScene, d.body);
    return d;
  }();
  return demo;
}

}  // namespace pomeseg::planning::test
