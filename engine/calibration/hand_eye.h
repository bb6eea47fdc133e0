/// @brief calibrateHandEye: the camera's mount on the hand from board views at known arm poses (OpenCV's AX = XB
/// solvers, then a joint reprojection refinement).
#pragma once

#include "engine/calibration/board_detection.h"
#include "engine/core/intrinsics.h"
#include "engine/core/pose.h"

#include <string>
#include <vector>

namespace pomeseg::calibration {

/// One view: where the hand was (right_hand in base, from the arm's joints) and the board corners seen there.
struct CalibrationView {
  int frame = 0;  ///< the session frame it came from
  core::Pose hand = core::Pose::Identity();
  BoardDetection detection;
};

struct HandEyeOptions {
  /// Refine the camera's focal lengths, principal point and k1, k2 from the same views (cv::calibrateCamera, the
  /// stated intrinsics as the start) before the board poses are computed: a camera's factory intrinsics are often
  /// a percent off, which moves every board pose along the view axis.
  bool refineIntrinsics = true;
  /// Also refine k1 and k2 (from 8 views up): for a lens whose stated distortion is missing or wrong. Off by default:
  /// on 10–15 views of one board distortion trades against the focal length, which moves the mount along the view
  /// axis.
  bool refineDistortion = false;
  /// Refine the best closed-form mount and the board's place in base (and, with refineIntrinsics, fx, fy, cx, cy)
  /// together by Levenberg–Marquardt on the corners' reprojection error over all views. The refined mount is chosen
  /// only when the views then agree within twice the corners' own noise; otherwise the arm's poses carry errors of
  /// their own and the best closed form is kept (with a warning saying by how much the views disagree).
  bool refine = true;
};

/// How well one mount explains the views: the board stands still, so every view's estimate of where it is in base
/// (hand · mount · board-in-camera) should agree; `spread*` is the RMS distance of the views' estimates from their
/// mean, `reprojectionPx` the RMS pixel error of the corners projected from that mean through each view's hand pose.
struct MountResidual {
  double spreadMm = 0.0;
  double spreadDeg = 0.0;
  double reprojectionPx = 0.0;
};

struct MethodResult {
  std::string method;  ///< tsai, park, horaud, andreff, daniilidis, refined
  core::Pose handToCamera = core::Pose::Identity();
  MountResidual residual;
};

struct HandEyeResult {
  core::CameraIntrinsics intrinsics;  ///< as used for the board poses (refined or as stated)
  double intrinsicsRmsPx = 0.0;       ///< cv::calibrateCamera's RMS reprojection error (refined only)
  double cornerNoisePx = 0.0;         ///< RMS error of each view's corners against its own board pose
  std::vector<MethodResult> methods;  ///< every closed form, then "refined" when asked
  std::size_t chosen = 0;             ///< the method with the smallest reprojection error
  core::Pose baseToBoard = core::Pose::Identity();
  std::vector<double> viewReprojectionPx;  ///< per view, with the chosen mount
  double largestRotationDeg = 0.0;         ///< the largest rotation between two views' hands (≥ 30° is good)
  std::vector<std::string> warnings;

  [[nodiscard]] const MethodResult& best() const { return methods.at(chosen); }
};

/// Solves for the hand-to-camera transform. Needs at least 3 views with the board (10–15 from varied orientations
/// give millimetres); throws core::InputError with fewer, or when the views do not turn the hand (all rotations
/// about one axis leave the mount undetermined).
[[nodiscard]] HandEyeResult calibrateHandEye(const std::vector<CalibrationView>& views,
                                             const core::CameraIntrinsics& intrinsics,
                                             const HandEyeOptions& options = {});

/// How well a given mount (e.g. the one in use before calibrating) explains the views, with the board poses from
/// `intrinsics` as stated.
[[nodiscard]] MountResidual mountResidual(const core::Pose& handToCamera, const std::vector<CalibrationView>& views,
                                          const core::CameraIntrinsics& intrinsics);

}  // namespace pomeseg::calibration
