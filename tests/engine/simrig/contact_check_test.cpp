// The simulated arm's contact check: a move that stays clear counts nothing, a move that stretches the arm straight
// into the trellis row counts a contact with its description; counts are per move.
#include "engine/simrig/contact_check.h"

#include "engine/robot/kinematics.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::simrig {
namespace {

TEST(ContactCheck, CountsMovesThatTouchTheTrueScene) {
  const sim::Scene scene = sim::generateScene(sim::loadPreset("trellis-demo", pomeseg::test::datasets()), 1);
  ContactCheck check(scene);
  const robot::SawyerModel model;
  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  // Staying at the neutral pose: clear of everything.
  check.check(robot::straightLineTrajectory(model, neutral, neutral, 0.5));
  EXPECT_EQ(check.counts().moves, 1U);
  EXPECT_EQ(check.counts().fixedContacts + check.counts().canopyContacts, 0U) << check.counts().descriptions.front();
  // All joints at zero: the arm stretched straight out along +x (about 1.1 m), through the row 0.8 m in front.
  check.check(robot::straightLineTrajectory(model, neutral, robot::JointVector::Zero(), 0.5));
  const ContactCounts c = check.counts();
  EXPECT_EQ(c.moves, 2U);
  EXPECT_EQ(c.fixedContacts + c.canopyContacts, 1U) << "one contact per move at most";
  ASSERT_EQ(c.descriptions.size(), 1U);
  EXPECT_EQ(c.descriptions[0].rfind("move 2: ", 0), 0U) << c.descriptions[0];
}

}  // namespace
}  // namespace pomeseg::simrig
