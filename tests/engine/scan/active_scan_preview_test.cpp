// The active scan's preview hook: every move is planned without moving, shown, then executed as
// previewed or skipped (the next candidate is tried); a stop during the preview ends the scan.
#include "engine/core/error.h"
#include "engine/io/data_paths.h"
#include "engine/scan/active_scan.h"
#include "engine/simrig/simulated_rig.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

namespace pomeseg::scan {
namespace {

using simrig::makeSimulatedRig;
using simrig::RigOptions;
using simrig::SimulatedRig;

SimulatedRig demoRig() {
  RigOptions options;
  options.preset = "trellis-demo";
  options.seed = 3;
  return makeSimulatedRig(options, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
}

ActiveScanOptions twoViews() {
  ActiveScanOptions options;
  options.views = 2;
  options.planner = "ranked";
  return options;
}

TEST(ActiveScanPreview, EveryMoveIsPreviewedWithoutMovingThenFollowed) {
  SimulatedRig rig = demoRig();
  ActiveScanOptions options = twoViews();
  std::vector<MovePreview> previews;
  std::vector<robot::JointVector> jointsAtPreview;
  std::vector<std::vector<robot::JointVector>> paths;
  options.preview = [&](const MovePreview& preview) {
    previews.push_back(preview);
    jointsAtPreview.push_back(*rig.liveJoints());
    paths.push_back(preview.planned->path);
    EXPECT_EQ(preview.planned->stage, "planned");
    return PreviewDecision::Execute;
  };
  const ActiveScanResult result = runActiveScan(*rig.camera, *rig.arm, options);
  ASSERT_EQ(result.views.size(), 2U);
  ASSERT_EQ(previews.size(), 2U);  // the start view and view 2
  EXPECT_EQ(previews[0].view, 0);
  EXPECT_EQ(previews[1].view, 1);
  for (std::size_t i = 0; i < previews.size(); ++i) {
    ASSERT_GE(paths[i].size(), 2U);
    // When the preview is shown the arm is still where the path starts.
    EXPECT_LT((jointsAtPreview[i] - paths[i].front()).cwiseAbs().maxCoeff(), 1e-9) << i;
    const devices::MoveResult& move = result.views[i].move;
    EXPECT_TRUE(move.success) << move.stage << ": " << move.reason;
    EXPECT_EQ(move.stage, "done");
    EXPECT_FALSE(move.attempts.empty()) << "the preview's planner attempts are kept";
    EXPECT_NE(move.planner, "given path");
    // The executed motion ends where the previewed path ends.
    EXPECT_LT((move.finalJoints - paths[i].back()).cwiseAbs().maxCoeff(), 0.01) << i;
  }
  EXPECT_LT((*rig.liveJoints() - paths[1].back()).cwiseAbs().maxCoeff(), 0.01);
}

TEST(ActiveScanPreview, ASkippedCandidateIsRejectedAndTheNextOneTried) {
  SimulatedRig rig = demoRig();
  ActiveScanOptions options = twoViews();
  int viewTwoPreviews = 0;
  options.preview = [&](const MovePreview& preview) {
    if (preview.view == 1 && viewTwoPreviews++ == 0) {
      return PreviewDecision::Skip;
    }
    return PreviewDecision::Execute;
  };
  const ActiveScanResult result = runActiveScan(*rig.camera, *rig.arm, options);
  ASSERT_EQ(result.views.size(), 2U);
  EXPECT_EQ(viewTwoPreviews, 2);
  EXPECT_EQ(result.views[1].attempts, 2);
  bool skippedNamed = false;
  for (const auto& candidate : result.views[1].candidateList) {
    skippedNamed = skippedNamed || candidate.why == "skipped by the operator";
  }
  EXPECT_TRUE(skippedNamed);
  ASSERT_FALSE(result.warnings.empty());
  EXPECT_NE(result.warnings.front().find("skipped by the operator"), std::string::npos) << result.warnings.front();
}

TEST(ActiveScanPreview, AStopDuringThePreviewEndsTheScanWithoutMoving) {
  SimulatedRig rig = demoRig();
  ActiveScanOptions options = twoViews();
  std::stop_source stop;
  robot::JointVector atStop = robot::JointVector::Zero();
  options.preview = [&](const MovePreview& preview) {
    if (preview.view == 1) {
      atStop = *rig.liveJoints();
      stop.request_stop();
    }
    return PreviewDecision::Execute;
  };
  EXPECT_THROW((void)runActiveScan(*rig.camera, *rig.arm, options, {}, stop.get_token()), core::Cancelled);
  EXPECT_APPROX_WITHIN(*rig.liveJoints(), atStop, 1e-12);
}

}  // namespace
}  // namespace pomeseg::scan
