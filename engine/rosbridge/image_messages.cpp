#include "engine/rosbridge/image_messages.h"

#include "engine/core/error.h"

#include <cmath>
#include <cstring>

namespace pomeseg::rosbridge {

bool isDepthEncoding(const std::string& e) {
  return e == "16UC1" || e == "mono16" || e == "32FC1";
}
bool isColorEncoding(const std::string& e) {
  return e == "rgb8" || e == "bgr8" || e == "rgba8" || e == "bgra8";
}

core::CameraIntrinsics intrinsicsOf(const RosCameraInfo& info) {
  core::CameraIntrinsics k;
  k.width = info.width;
  k.height = info.height;
  k.fx = info.k[0];
  k.fy = info.k[4];
  k.cx = info.k[2];
  k.cy = info.k[5];
  return k;
}

std::vector<double> depthMetres(const RosImage& image, double units, const std::string& source) {
  if (!isDepthEncoding(image.encoding)) {
    throw core::InputError(source, image.topic + ": depth encoding '" + image.encoding +
                                       "' is not supported (16UC1, mono16: raw units; 32FC1: metres)");
  }
  const std::size_t bytes = image.encoding == "32FC1" ? 4 : 2;
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) * bytes;
  if (image.width <= 0 || image.height <= 0 || image.step < rowBytes ||
      image.data.size() < static_cast<std::size_t>(image.step) * static_cast<std::size_t>(image.height)) {
    throw core::InputError(source, image.topic + ": a depth image holds " + std::to_string(image.data.size()) +
                                       " bytes, too few for " + std::to_string(image.width) + " x " +
                                       std::to_string(image.height) + " " + image.encoding + " with a row step of " +
                                       std::to_string(image.step));
  }
  std::vector<double> out(static_cast<std::size_t>(image.width) * image.height, std::nan(""));
  for (int v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (int u = 0; u < image.width; ++u) {
      const std::uint8_t* p = row + static_cast<std::size_t>(u) * bytes;
      double metres = 0.0;
      if (bytes == 4) {
        float f = 0.0F;
        std::memcpy(&f, p, 4);
        metres = f;
      } else {
        const auto raw = image.bigEndian ? static_cast<std::uint16_t>((p[0] << 8) | p[1])
                                         : static_cast<std::uint16_t>(p[0] | (p[1] << 8));
        metres = raw == 0xFFFF ? 0.0 : raw * units;  // 65535: no data (some firmware), not 65.5 m
      }
      if (std::isfinite(metres) && metres > 0.0) {
        out[static_cast<std::size_t>(v) * image.width + u] = metres;
      }
    }
  }
  return out;
}

core::ImageRgb8 colorImage(const RosImage& image, const std::string& source) {
  if (!isColorEncoding(image.encoding)) {
    throw core::InputError(
        source, image.topic + ": colour encoding '" + image.encoding + "' is not supported (rgb8, bgr8, rgba8, bgra8)");
  }
  const int channels = image.encoding == "rgba8" || image.encoding == "bgra8" ? 4 : 3;
  const bool bgr = image.encoding[0] == 'b';
  if (image.width <= 0 || image.height <= 0 ||
      image.step < static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels) ||
      image.data.size() < static_cast<std::size_t>(image.step) * static_cast<std::size_t>(image.height)) {
    throw core::InputError(source, image.topic + ": a colour image holds too few bytes for " +
                                       std::to_string(image.width) + " x " + std::to_string(image.height) + " " +
                                       image.encoding);
  }
  core::ImageRgb8 out(image.width, image.height, 3);
  for (int v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (int u = 0; u < image.width; ++u) {
      const std::uint8_t* p = row + static_cast<std::size_t>(u) * channels;
      out.at(u, v, 0) = bgr ? p[2] : p[0];
      out.at(u, v, 1) = p[1];
      out.at(u, v, 2) = bgr ? p[0] : p[2];
    }
  }
  return out;
}

}  // namespace pomeseg::rosbridge
