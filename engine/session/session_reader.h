/// @brief SessionReader: opens and validates a session folder and reads its frames back (playback).
#pragma once

#include "engine/session/session.h"

#include <filesystem>
#include <optional>
#include <vector>

namespace pomeseg::session {

/// Opening checks session.json (format, version, camera, frames: indices and stamps increasing,
/// files present, joints finite), poses.txt (one valid TUM line per frame, stamps matching) and,
/// when present, scene_gt.json. readFrame() also checks each image's type and size. Every problem
/// is a core::InputError naming the file and what is wrong.
///
/// Threading: const methods are safe from several threads.
class SessionReader {
 public:
  explicit SessionReader(std::filesystem::path directory);

  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] const core::CameraIntrinsics& camera() const { return camera_; }
  [[nodiscard]] const std::vector<FrameInfo>& frames() const { return frames_; }
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  /// Reported camera poses (poses.txt), one per frame, or empty when the session has none.
  [[nodiscard]] const std::vector<core::Pose>& poses() const { return poses_; }
  [[nodiscard]] const std::optional<SceneGroundTruth>& groundTruth() const { return truth_; }
  [[nodiscard]] const nlohmann::json& manifest() const { return manifest_; }

  /// Loads frame `i` (0-based position in frames()).
  [[nodiscard]] Frame readFrame(std::size_t i) const;

 private:
  void readManifest();
  void readPoses();
  void readGroundTruth();

  std::filesystem::path directory_;
  nlohmann::json manifest_;
  core::CameraIntrinsics camera_;
  std::vector<FrameInfo> frames_;
  std::vector<core::Pose> poses_;
  std::optional<SceneGroundTruth> truth_;
};

}  // namespace pomeseg::session
