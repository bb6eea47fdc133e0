/// @brief Mount files (mount.json): where the camera's optical frame sits on the hand, as calibrated or nominal.
#pragma once

#include "engine/robot/kinematics.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace pomeseg::robot {

inline constexpr const char* kMountFormat = "pomeseg-mount";
inline constexpr int kMountVersion = 1;

/// A mount and what it came from: `calibration` is what `pomeseg-cli calibrate hand-eye` measured (method, views,
/// residuals; free-form, kept as read), null for the nominal bracket.
struct MountRecord {
  CameraMount mount;
  std::string source = "nominal";  ///< "nominal", "calibrate hand-eye", or a user's note
  nlohmann::json calibration = nullptr;
};

/// The document of docs/interfaces.md, "Mount file": {"format": "pomeseg-mount", "version": 1, "parent":
/// "right_hand", "child": "camera_optical", "translation_m": [x, y, z], "rotation_xyzw": [qx, qy, qz, qw],
/// "source": "...", "calibration": {...}}.
[[nodiscard]] nlohmann::json mountToJson(const MountRecord& record);
/// Throws core::InputError naming `source` and the field at fault (another format, a newer version, a value that is
/// not finite, a quaternion whose norm is not 1 within 1e-3, a camera more than 0.5 m from the flange).
[[nodiscard]] MountRecord mountFromJson(const nlohmann::json& json, const std::string& source);
/// Reads a mount file (missing, not JSON, over 1 MiB: core::InputError naming it).
[[nodiscard]] MountRecord readMountFile(const std::filesystem::path& path);
/// Writes it atomically.
void writeMountFile(const std::filesystem::path& path, const MountRecord& record);

}  // namespace pomeseg::robot
