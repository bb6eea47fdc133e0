// Hand-eye calibration end to end on the simulator: a printed chessboard in the scene, views from a simulated arm
// whose camera sits off the nominal mount, the board found in each colour image, and the mount recovered.
#include "engine/calibration/hand_eye.h"

#include "engine/calibration/board_detection.h"
#include "engine/core/error.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <iostream>
#include <numbers>

namespace pomeseg::calibration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct BoardSession {
  sim::SimulatedSession session;
  core::Pose trueMount;
};

/// A board session: `views` views around the board, the camera truly `mountErrorMm` / `mountErrorDeg` off the nominal
/// mount, the encoders' offsets σ `jointOffsetDeg`.
BoardSession boardSession(std::uint64_t seed, int views, double mountErrorMm, double mountErrorDeg,
                          double jointOffsetDeg) {
  const sim::SceneSpec spec = sim::readSceneSpec(test::datasets() / "scenes" / "calibration-board.json");
  sim::SimulationOptions options;
  options.views = views;
  options.seed = seed;
  options.pattern.radius = options.pattern.standoff;
  options.pattern.centreZ = spec.board->centre.z();
  options.pattern.rollDeg = 25.0;
  options.aim = sim::ScanAim{spec.board->centre.x(), spec.board->centre.y()};
  options.calibration.handEyeTranslation = mountErrorMm / 1000.0;
  options.calibration.handEyeRotation = mountErrorDeg * kDeg;
  options.calibration.jointOffsetSigma = jointOffsetDeg * kDeg;
  BoardSession out{sim::simulateSession(spec, options), core::Pose::Identity()};
  out.trueMount = sim::cellErrors(options.calibration.seeded(seed)).mount.handToCamera;
  return out;
}

std::vector<CalibrationView> detect(const sim::SimulatedSession& session, const CalibrationBoard& board) {
  std::vector<CalibrationView> views;
  const robot::SawyerModel model;
  for (const auto& v : session.views) {
    auto found = detectBoard(v.frame.color, board);
    if (found) {
      views.push_back({v.index, robot::handPose(model, v.joints), std::move(*found)});
    }
  }
  return views;
}

TEST(HandEye, RecoversAnOffNominalMountFromTwelveSimulatedViews) {
  const CalibrationBoard board = parseCalibrationBoard("chessboard:9x6:0.03");
  const BoardSession s = boardSession(7, 12, 10.0, 2.0, 0.0);
  const std::vector<CalibrationView> views = detect(s.session, board);
  ASSERT_GE(views.size(), 10U);
  // The simulated truth itself: with the true mount the board stands still in base.
  const MountResidual atTruth = mountResidual(s.trueMount, views, s.session.options.intrinsics);
  std::cout << "[ measured ] the true mount: board spread " << atTruth.spreadMm << " mm, " << atTruth.spreadDeg
            << " deg, reprojection " << atTruth.reprojectionPx << " px\n";
  const HandEyeResult r = calibrateHandEye(views, s.session.options.intrinsics);
  for (const auto& m : r.methods) {
    const core::PoseDifference d = core::poseDifference(m.handToCamera, s.trueMount);
    std::cout << "[ measured ] " << m.method << ": " << d.translation * 1000 << " mm, " << d.rotation / kDeg
              << " deg from the true mount; reprojection " << m.residual.reprojectionPx << " px\n";
  }
  const core::PoseDifference error = core::poseDifference(r.best().handToCamera, s.trueMount);
  EXPECT_LT(error.translation, 0.002);
  EXPECT_LT(error.rotation, 0.2 * kDeg);
}

TEST(HandEye, AnArmWithEncoderOffsetsKeepsTheClosedFormAndSaysWhy) {
  // Encoder zero offsets (σ 0.1° per joint) make the hand poses wrong by millimetres, pose by pose: the views then
  // disagree by far more than the corners' noise, and the refinement would bend the mount to absorb the arm's error.
  const CalibrationBoard board = parseCalibrationBoard("chessboard:9x6:0.03");
  const BoardSession s = boardSession(7, 12, 10.0, 2.0, 0.1);
  const HandEyeResult r = calibrateHandEye(detect(s.session, board), s.session.options.intrinsics);
  EXPECT_NE(r.best().method, "refined");
  bool said = false;
  for (const auto& w : r.warnings) {
    said = said || w.find("kinematic calibration") != std::string::npos;
  }
  EXPECT_TRUE(said) << "the warning names the arm's calibration as the limit";
  const core::PoseDifference error = core::poseDifference(r.best().handToCamera, s.trueMount);
  std::cout << "[ measured ] with encoder offsets: " << r.best().method << " " << error.translation * 1000 << " mm, "
            << error.rotation / kDeg << " deg\n";
  EXPECT_LT(error.translation, 0.005);
  EXPECT_LT(error.rotation, 0.5 * kDeg);
}

TEST(HandEye, TooFewViewsOrNoRotationAreRefused) {
  const CalibrationBoard board = parseCalibrationBoard("chessboard:9x6:0.03");
  const BoardSession s = boardSession(8, 3, 10.0, 2.0, 0.0);
  std::vector<CalibrationView> views = detect(s.session, board);
  ASSERT_EQ(views.size(), 3U);
  std::vector<CalibrationView> two(views.begin(), views.begin() + 2);
  EXPECT_THROW((void)calibrateHandEye(two, s.session.options.intrinsics), core::InputError);
  std::vector<CalibrationView> still = {views[0], views[0], views[0]};  // the hand never turns
  try {
    (void)calibrateHandEye(still, s.session.options.intrinsics);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("turn the wrist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pomeseg::calibration
