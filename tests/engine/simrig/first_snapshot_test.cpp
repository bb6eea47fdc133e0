// Fixed-pattern scans aim from a first snapshot of the row, as a real scan must: the estimate is close to the
// scene's own trellis (which it never reads), and the views planned around it are reachable.
#include "engine/simrig/first_snapshot.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <iostream>

namespace pomeseg::simrig {
namespace {

TEST(FirstSnapshot, TheAimIsEstimatedFromTheRowNotReadFromTheScene) {
  for (const char* preset : {"trellis-demo", "trellis-dense"}) {
    for (const std::uint64_t seed : {3U, 4U}) {
      const sim::SceneSpec spec = sim::loadPreset(preset, test::datasets());
      sim::SimulationOptions options;
      options.seed = seed;
      const sim::ScanAim aim = aimFromFirstSnapshot(spec, options);
      const sim::ScanAim truth = sim::trueAim(spec);
      std::cout << "[ measured ] " << preset << " seed " << seed << ": canopy front " << aim.canopyX << " m (true "
                << truth.canopyX << "), row middle " << aim.centreY << " m (true " << truth.centreY << ")\n";
      EXPECT_NEAR(aim.canopyX, truth.canopyX, 0.08) << preset << " " << seed;
      EXPECT_NEAR(aim.centreY, truth.centreY, 0.25) << preset << " " << seed;
    }
  }
}

TEST(FirstSnapshot, ASessionIsAimedFromItAndAnIdealAimIsStillPossible) {
  const sim::SceneSpec spec = sim::loadPreset("trellis-demo", test::datasets());
  sim::SimulationOptions options;
  options.views = 2;
  const sim::SimulatedSession session = simulateAimedSession(spec, options);
  ASSERT_EQ(session.views.size(), 2U);
  ASSERT_TRUE(session.options.aim.has_value()) << "the session records the aim it used";
  EXPECT_NE(session.options.aim->canopyX, sim::trueAim(spec).canopyX);
  options.aim = sim::trueAim(spec);  // ideal data, when a test needs it
  EXPECT_EQ(simulateAimedSession(spec, options).options.aim->canopyX, sim::trueAim(spec).canopyX);
  options.aim.reset();
  EXPECT_THROW((void)sim::simulateSession(spec, options), core::InputError) << "sim never aims by itself";
}

}  // namespace
}  // namespace pomeseg::simrig
