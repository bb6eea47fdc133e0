/// @brief SessionCamera: plays a recorded or simulated session folder back as a CameraSource.
#pragma once

#include "engine/devices/camera_source.h"
#include "engine/session/session_reader.h"

#include <filesystem>

namespace pomeseg::devices {

/// Threading: as CameraSource.
class SessionCamera final : public CameraSource {
 public:
  explicit SessionCamera(const std::filesystem::path& directory);

  [[nodiscard]] const core::CameraIntrinsics& intrinsics() const override { return reader_.camera(); }
  [[nodiscard]] std::optional<RgbdFrame> grab(const std::stop_token& stop) override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] const session::SessionReader& reader() const { return reader_; }
  [[nodiscard]] std::size_t position() const { return next_; }
  void rewind() { next_ = 0; }

 private:
  session::SessionReader reader_;
  std::size_t next_ = 0;
};

}  // namespace pomeseg::devices
