#include "engine/calibration/session_views.h"

#include "engine/robot/sawyer.h"

namespace pomeseg::calibration {

SessionViews collectBoardViews(const session::SessionReader& session, const CalibrationBoard& board,
                               const robot::CameraMount& reportedWith, const core::Progress& progress,
                               const std::stop_token& stop) {
  SessionViews out;
  const robot::SawyerModel model;
  for (std::size_t i = 0; i < session.size(); ++i) {
    core::throwIfStopRequested(stop);
    progress.report(static_cast<double>(i) / static_cast<double>(session.size()),
                    "frame " + std::to_string(i + 1) + " of " + std::to_string(session.size()));
    const session::FrameInfo& info = session.frames()[i];
    const std::string name = "frame " + std::to_string(info.index);
    CalibrationView view;
    view.frame = info.index;
    if (info.joints) {
      view.hand = robot::handPose(model, robot::jointsFromArray(*info.joints));
    } else if (i < session.poses().size()) {
      out.handFromJoints = false;
      view.hand = session.poses()[i] * reportedWith.handToCamera.inverse();
    } else {
      out.skipped.push_back(name + ": no joints and no reported pose");
      continue;
    }
    const session::Frame frame = session.readFrame(i);
    std::optional<BoardDetection> detection = detectBoard(frame.color, board);
    if (!detection) {
      out.skipped.push_back(name + ": the board (" + board.describe() + ") was not found");
      continue;
    }
    view.detection = std::move(*detection);
    out.views.push_back(std::move(view));
  }
  progress.report(
      1.0, "board found in " + std::to_string(out.views.size()) + " of " + std::to_string(session.size()) + " frames");
  return out;
}

}  // namespace pomeseg::calibration
