/// @brief CameraSource: where RGB-D frames come from (simulated SR300, session playback, later real devices).
#pragma once

#include "engine/core/rgbd_frame.h"

#include <optional>
#include <stop_token>
#include <string>

namespace pomeseg::devices {

using core::RgbdFrame;

/// A source of frames.
///
/// Threading: a source is used by one thread at a time (the engine's scan worker); grab() may
/// block until a frame arrives and must return within a bounded time or honour `stop`.
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  CameraSource() = default;
  CameraSource(const CameraSource&) = delete;
  CameraSource& operator=(const CameraSource&) = delete;

  [[nodiscard]] virtual const core::CameraIntrinsics& intrinsics() const = 0;
  /// The next frame; nullopt when a finite source (a recording) is exhausted. Throws
  /// core::InputError on bad data or a device failure, with the reason.
  [[nodiscard]] virtual std::optional<RgbdFrame> grab(const std::stop_token& stop) = 0;
  /// One line for logs and the GUI, e.g. "session /data/scan1 (5 frames)".
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace pomeseg::devices
