/// @brief SessionWriter: writes a session folder frame by frame (PNG images, session.json, poses.txt).
#pragma once

#include "engine/session/session.h"

#include <filesystem>
#include <vector>

namespace pomeseg::session {

/// Creates DIR/{color,depth,labels}/ and writes each frame's images as it is added; finish()
/// writes session.json and poses.txt (both atomically). A folder that already holds a session is
/// refused unless `overwrite`.
///
/// Threading: one thread at a time.
class SessionWriter {
 public:
  SessionWriter(std::filesystem::path directory, core::CameraIntrinsics camera, bool overwrite = false);

  /// Writes the frame's images; its index and stamp must increase. Image sizes must match the camera.
  void add(const Frame& frame);
  /// Writes session.json (with `extra` merged in, e.g. {"source": "simulator"}) and poses.txt.
  void finish(const nlohmann::json& extra = nlohmann::json::object());

  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] std::size_t frameCount() const { return frames_.size(); }

 private:
  std::filesystem::path directory_;
  core::CameraIntrinsics camera_;
  std::vector<FrameInfo> frames_;
  std::vector<std::optional<core::Pose>> poses_;
};

/// Writes DIR/scene_gt.json atomically.
void writeSceneGroundTruth(const std::filesystem::path& directory, const SceneGroundTruth& truth);

}  // namespace pomeseg::session
