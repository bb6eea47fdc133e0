/// @brief Scan viewpoints for simulated sessions: camera poses on a sphere patch facing the trellis, with IK.
#pragma once

#include "engine/core/pose.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/kinematics.h"
#include "engine/sim/scene_spec.h"

#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::sim {

/// Cameras lie on a sphere of `radius` around a centre behind the trellis, so that at the patch's
/// middle the camera is `standoff` metres in front of the canopy, looking at the centre; the patch
/// spans ±azimuth and ±elevation. A gentle sphere of views like the paper's scan.
struct ScanPattern {
  double standoff = 0.45;      ///< m from the canopy (the SR300's 0.2–1.2 m sweet spot)
  double radius = 1.1;         ///< m
  double azimuthDeg = 22.0;    ///< half-range
  double elevationDeg = 18.0;  ///< half-range
  double centreZ = 0.35;       ///< m, height of the patch's middle in base
  /// Each view turned about its optical axis by up to ±rollDeg (spread over the views): a calibration session's
  /// wrist must turn about several axes. 0 keeps the image upright.
  double rollDeg = 0.0;
};

/// Where a fixed-pattern scan aims: the canopy's front (x, along the robot's forward axis) and the middle of the row
/// (y), as estimated from a first snapshot (simrig::aimFromFirstSnapshot) — never read off the scene. trueAim() gives
/// the scene's own, for tests that need ideal data.
struct ScanAim {
  double canopyX = 0.82;
  double centreY = 0.0;
};

/// The scene's true canopy front (a few centimetres in front of the wire plane) and row middle: ideal data only.
[[nodiscard]] ScanAim trueAim(const SceneSpec& scene);

struct ScanView {
  core::Pose camera;
  robot::JointVector joints = robot::JointVector::Zero();
};

/// `views` reachable viewpoints in snake order (neighbouring views are close in joint space).
/// Unreachable candidates are pulled towards the middle of the patch and retried; a view that
/// still fails is reported in `warnings` and replaced by the next candidate. Throws
/// core::InputError when fewer than `views` reachable poses exist.
[[nodiscard]] std::vector<ScanView> planScanViews(const ScanAim& aim, const ScanPattern& pattern, int views,
                                                  const robot::SawyerModel& model, const robot::CameraMount& mount,
                                                  const robot::JointVector& start, std::vector<std::string>& warnings,
                                                  const std::stop_token& stop = {});

}  // namespace pomeseg::sim
