#include "engine/core/error.h"
#include "engine/planning/hinge_qp.h"
#include "engine/planning/planner.h"
#include "engine/planning/ranked_planner.h"
#include "engine/planning/viewpoint_planner.h"
#include "tests/engine/planning/planning_fixture.h"

#include <gtest/gtest.h>

#include <random>

namespace pomeseg::planning {
namespace {

const robot::JointVector kNeutral = *robot::SawyerModel::namedPose("neutral");

/// Requests between reachable viewpoints of trellis-demo whose straight joint line collides.
const std::vector<PlanRequest>& hardRequests() {
  static const std::vector<PlanRequest> requests = [] {
    const auto& demo = test::demoPlanning();
    TrellisPlane plane;
    plane.point = {0.82, 0.0, 0.35};
    plane.normal = -Eigen::Vector3d::UnitX();
    plane.extentZ = {-0.4, 1.1};
    ViewSphereOptions sphere;
    sphere.candidates = 80;
    sphere.seed = 5;
    const auto candidates =
        viewCandidates(plane, sphere, demo.body->model(), demo.body->mount(), *demo.context.checker, kNeutral);
    std::vector<PlanRequest> out;
    for (std::size_t a = 0; a < candidates.size() && out.size() < 4; ++a) {
      for (std::size_t b = a + 1; b < candidates.size() && out.size() < 4; ++b) {
        if (candidates[a].reachable && candidates[b].reachable &&
            demo.context.checker->checkSegment(candidates[a].joints, candidates[b].joints).collision) {
          out.push_back({candidates[a].joints, candidates[b].joints, 3.0});
          a += 7;  // spread the pairs over the patch
          break;
        }
      }
    }
    return out;
  }();
  return requests;
}

TEST(HingeQp, MatchesABruteForceMinimum) {
  // min ½‖x‖² − x₀ + 3·max(0, 1 − x₀ − x₁), −2 ≤ x ≤ 2: a grid search finds the same value.
  HingeQp qp;
  qp.p = Eigen::Matrix2d::Identity();
  qp.q = Eigen::Vector2d(-1.0, 0.0);
  qp.g = Eigen::RowVector2d(1.0, 1.0);
  qp.b = Eigen::VectorXd::Constant(1, 1.0);
  qp.w = Eigen::VectorXd::Constant(1, 3.0);
  qp.lo = Eigen::Vector2d::Constant(-2.0);
  qp.hi = Eigen::Vector2d::Constant(2.0);
  const HingeQpSolution s = solveHingeQp(qp, Eigen::Vector2d::Zero(), {1.0, 4000, 1e-9});
  double best = 1e9;
  for (double x0 = -2.0; x0 <= 2.0; x0 += 0.002) {
    for (double x1 = -2.0; x1 <= 2.0; x1 += 0.002) {
      best = std::min(best, HingeQpSolution::objective(qp, Eigen::Vector2d(x0, x1)));
    }
  }
  EXPECT_NEAR(HingeQpSolution::objective(qp, s.x), best, 1e-4);
  EXPECT_NEAR(s.x[0] + s.x[1], 1.0, 1e-3);  // the hinge is active at the optimum
  // The box binds when the unconstrained optimum lies outside it.
  qp.q = Eigen::Vector2d(-5.0, 0.0);
  const HingeQpSolution boxed = solveHingeQp(qp, Eigen::Vector2d::Zero(), {1.0, 4000, 1e-9});
  EXPECT_NEAR(boxed.x[0], 2.0, 1e-6);
}

TEST(Planners, EachOptimiserAndRrtSolvesRequestsWhoseStraightLineCollides) {
  const auto& demo = test::demoPlanning();
  ASSERT_GE(hardRequests().size(), 3U);
  for (const std::string name : {"trajopt", "gpmp2", "chomp", "rrtconnect", "ranked+rrt"}) {
    const auto planner = makePlanner(name, demo.context);
    int solved = 0;
    std::string failures;
    const bool complete = name == "rrtconnect" || name == "ranked+rrt";
    for (PlanRequest request : hardRequests()) {
      // The sampling planner is complete only in the limit: give it room on a loaded machine
      // (it usually answers in well under a second).
      request.timeout = complete ? 10.0 : request.timeout;
      const PlanResult r = planner->plan(request);
      if (!r.success) {
        failures += " [" + r.reason + " after " + std::to_string(r.seconds) + " s]";
      }
      if (r.success) {
        ++solved;
        // At the resolution every planner and the motion service validate with (the padded
        // model covers what falls between checks).
        EXPECT_EQ(pathProblem(*demo.context.checker, r.path, request, demo.context.validationResolution), "") << name;
        EXPECT_TRUE(r.reason.empty()) << name;
      } else {
        EXPECT_FALSE(r.reason.empty()) << name;
        EXPECT_TRUE(r.path.empty() || !pathProblem(*demo.context.checker, r.path, request, 0.01).empty()) << name;
      }
      EXPECT_LT(r.seconds, request.timeout + 1.5) << name;
    }
    // Single optimisers may miss a hard one; RRT-Connect and the ranked fallback may not.
    const int expected =
        complete ? static_cast<int>(hardRequests().size()) : static_cast<int>(hardRequests().size()) - 2;
    EXPECT_GE(solved, expected) << name << failures;
  }
}

TEST(RankedPlanner, ReportsEveryOptimiserAndTheWinner) {
  const auto& demo = test::demoPlanning();
  RankedPlanner ranked(demo.context, false);
  const PlanResult r = ranked.plan(hardRequests().front());
  ASSERT_TRUE(r.success) << r.reason;
  ASSERT_EQ(r.attempts.size(), 3U);
  int winners = 0;
  for (const auto& a : r.attempts) {
    winners += a.success && a.planner == r.planner ? 1 : 0;
  }
  EXPECT_GE(winners, 1);
}

TEST(RankedPlanner, AnImpossibleGoalFailsWithEveryReasonAndRrtLast) {
  const auto& demo = test::demoPlanning();
  PlanRequest request;
  request.start = kNeutral;
  request.goal = robot::JointVector::Zero();  // the stretched arm sits in the canopy
  request.timeout = 0.5;
  RankedPlanner ranked(demo.context, true, 0.3);
  const PlanResult r = ranked.plan(request);
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.attempts.size(), 4U);
  EXPECT_EQ(r.attempts.back().planner, "rrtconnect");
  for (const char* name : {"trajopt", "gpmp2", "chomp", "rrtconnect"}) {
    EXPECT_NE(r.reason.find(name), std::string::npos) << r.reason;
  }
}

TEST(RankedPlanner, AStopRequestCancelsEveryPlannerPromptly) {
  const auto& demo = test::demoPlanning();
  RankedPlanner ranked(demo.context, true);
  std::stop_source stop;
  stop.request_stop();
  PlanRequest request = hardRequests().front();
  request.timeout = 30.0;
  const PlanResult r = ranked.plan(request, stop.get_token());
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(r.seconds, 2.0);
}

TEST(Planners, UnknownNamesAreRefused) {
  EXPECT_THROW((void)makePlanner("teleport", test::demoPlanning().context), core::InputError);
}

}  // namespace
}  // namespace pomeseg::planning
