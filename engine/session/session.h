/// @brief Session: the recorded/simulated view sequence format (session.json, PNG images, poses.txt, scene_gt.json).
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/pose.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::session {

/// One frame's entry in session.json (paths relative to the session folder).
struct FrameInfo {
  int index = 0;
  double stamp = 0.0;                           ///< seconds
  std::string color;                            ///< e.g. color/000000.png
  std::string depth;                            ///< e.g. depth/000000.png
  std::string labels;                           ///< e.g. labels/000000.png; empty when the session has no labels
  std::optional<std::array<double, 7>> joints;  ///< right_j0..right_j6 when an arm recorded them
};

/// A frame with its images and the camera pose the arm reported (poses.txt).
struct Frame {
  FrameInfo info;
  core::ImageRgb8 color;
  core::ImageU16 depth;
  std::optional<core::ImageU16> labels;
  std::optional<core::Pose> reportedPose;
};

/// Ground truth of a simulated session (scene_gt.json), in base.
struct AppleGroundTruth {
  int id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double visibleFraction = 0.0;
  int cluster = -1;
};

struct InstanceGroundTruth {
  int id = 0;
  std::string cls;  ///< apple, leaf, branch, wire, post, background
};

struct SceneGroundTruth {
  std::vector<AppleGroundTruth> apples;
  std::vector<InstanceGroundTruth> instances;
  std::vector<core::Pose> truePoses;                   ///< camera optical frame per frame, without FK error
  nlohmann::json metadata = nlohmann::json::object();  ///< scene name, seed, noise model, FK error, ...

  /// Class name of an instance id ("" if unknown, "none" for 0).
  [[nodiscard]] std::string classOf(int id) const;
};

constexpr const char* kFormat = "pomeseg-session";
constexpr int kVersion = 1;

/// intrinsics.json object <-> CameraIntrinsics.
[[nodiscard]] nlohmann::json intrinsicsToJson(const core::CameraIntrinsics& k);
/// Throws core::InputError naming `source` and the bad field.
[[nodiscard]] core::CameraIntrinsics intrinsicsFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace pomeseg::session
