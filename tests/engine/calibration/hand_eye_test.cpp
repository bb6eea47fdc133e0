// Hand-eye calibration end to end on the simulator: a printed chessboard in the scene, views from a simulated arm
// whose camera sits off the nominal mount, the board found in each colour image, and the mount recovered.
#include "engine/calibration/hand_eye.h"

#include "engine/calibration/board_detection.h"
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

}  // namespace
}  // namespace pomeseg::calibration
