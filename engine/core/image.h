/// @brief Image<T>: a plain row-major image value type (colour, depth, labels) with no OpenCV in the API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pomeseg::core {

/// Row-major, interleaved image. `channels` values per pixel; pixel (u, v) starts at
/// (v * width + u) * channels. Threading: a plain value.
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c = 1, T fill = T{})
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, fill) {}

  [[nodiscard]] bool empty() const { return data.empty(); }
  [[nodiscard]] std::size_t pixels() const { return static_cast<std::size_t>(width) * height; }
  [[nodiscard]] std::size_t index(int u, int v, int c = 0) const {
    return (static_cast<std::size_t>(v) * width + u) * channels + c;
  }
  [[nodiscard]] T& at(int u, int v, int c = 0) { return data[index(u, v, c)]; }
  [[nodiscard]] const T& at(int u, int v, int c = 0) const { return data[index(u, v, c)]; }
  [[nodiscard]] bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  friend bool operator==(const Image&, const Image&) = default;
};

using ImageRgb8 = Image<std::uint8_t>;  ///< 3 channels, R G B
using ImageU16 = Image<std::uint16_t>;  ///< 1 channel: raw depth units or instance labels
using ImageF32 = Image<float>;          ///< 1 channel: metric depth and similar

}  // namespace pomeseg::core
