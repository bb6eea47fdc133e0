/// @brief sensor_msgs images and CameraInfo (as plain RosImage / RosCameraInfo) to pomeseg images and intrinsics.
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/rosbridge/ros_client.h"

#include <string>
#include <vector>

namespace pomeseg::rosbridge {

[[nodiscard]] bool isDepthEncoding(const std::string& encoding);  ///< 16UC1, mono16, 32FC1
[[nodiscard]] bool isColorEncoding(const std::string& encoding);  ///< rgb8, bgr8, rgba8, bgra8

/// fx, fy, cx, cy and the size from K (depthScale left at its default).
[[nodiscard]] core::CameraIntrinsics intrinsicsOf(const RosCameraInfo& info);

/// Depth in metres per pixel (NaN: no reading). 16UC1 / mono16 are raw units × `units` (either
/// byte order), 32FC1 metres. Throws core::InputError (subject `source`) for another encoding or
/// an image with fewer bytes than its size and step say.
[[nodiscard]] std::vector<double> depthMetres(const RosImage& image, double units, const std::string& source);

/// RGB, from rgb8 / bgr8 / rgba8 / bgra8; throws core::InputError otherwise or when short.
[[nodiscard]] core::ImageRgb8 colorImage(const RosImage& image, const std::string& source);

}  // namespace pomeseg::rosbridge
