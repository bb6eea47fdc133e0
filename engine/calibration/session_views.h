/// @brief collectBoardViews: the calibration views of a recorded session (board corners, and the hand pose from the
/// arm's recorded joints).
#pragma once

#include "engine/calibration/hand_eye.h"
#include "engine/core/progress.h"
#include "engine/robot/kinematics.h"
#include "engine/session/session_reader.h"

#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::calibration {

struct SessionViews {
  std::vector<CalibrationView> views;
  std::vector<std::string> skipped;  ///< one line per frame left out, and why
  bool handFromJoints = true;        ///< false: hand poses came from poses.txt and `reportedWith` (no joints recorded)
};

/// Detects the board in every frame of the session and pairs it with the hand's pose: forward kinematics of the
/// frame's recorded joints (session.json), or, for a session without joints, its reported camera pose (poses.txt)
/// times `reportedWith`⁻¹ (the mount the recorder used). Frames without the board are skipped and listed. A stop
/// request ends it with core::Cancelled.
[[nodiscard]] SessionViews collectBoardViews(const session::SessionReader& session, const CalibrationBoard& board,
                                             const robot::CameraMount& reportedWith = {},
                                             const core::Progress& progress = {}, const std::stop_token& stop = {});

}  // namespace pomeseg::calibration
