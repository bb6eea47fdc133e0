/// @brief PNG reading and writing for colour (8-bit RGB) and 16-bit single-channel images (depth, labels).
#pragma once

#include "engine/core/image.h"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>

namespace pomeseg::io {

/// What a PNG's IHDR chunk declares, read without decoding anything.
struct PngHeader {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int channels = 0;         ///< as decoded (a palette decodes to 3)
  int bytesPerChannel = 0;  ///< 1 or 2
  /// Bytes of the decoded pixels, `copies` times; the largest uint64 when that does not fit one (2^31 x 2^31 RGBA16).
  [[nodiscard]] std::uint64_t decodedBytes(std::uint64_t copies = 1) const {
    const long double bytes = static_cast<long double>(width) * height * channels * bytesPerChannel * copies;
    return bytes >= 1.8e19L ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(bytes);
  }
};

/// The header of a PNG file; nullopt when the file is not a PNG (another format OpenCV reads). Throws
/// core::InputError when it is a PNG whose IHDR is missing or declares a zero size, a bit depth or colour type PNG
/// does not have.
[[nodiscard]] std::optional<PngHeader> readPngHeader(const std::filesystem::path& path);

/// Reads an 8-bit colour image (grey and RGBA are converted to RGB). Throws core::InputError
/// naming the file when it is missing, undecodable, or not 8-bit, and before decoding when the PNG's declared size
/// would take more memory than the ceiling (core::memoryCeiling).
[[nodiscard]] core::ImageRgb8 readColorImage(const std::filesystem::path& path);

/// Reads a 16-bit single-channel PNG (depth in raw units, or instance labels). 8-bit or
/// multi-channel images are rejected with a message that says so.
[[nodiscard]] core::ImageU16 readU16Image(const std::filesystem::path& path);

/// Reads a 32-bit float single-channel image (TIFF, EXR or PFM): metric depth in metres.
[[nodiscard]] core::ImageF32 readF32Image(const std::filesystem::path& path);

/// True when the file is a 32-bit float image (so it holds metres, not raw depth units).
[[nodiscard]] bool isFloatImage(const std::filesystem::path& path);

/// Writes a 32-bit float single-channel TIFF, atomically (metric depth for tests and tools).
void writeF32Tiff(const std::filesystem::path& path, const core::ImageF32& image);

/// Writes RGB as an 8-bit PNG, atomically (temporary file + rename).
void writeColorPng(const std::filesystem::path& path, const core::ImageRgb8& image);
/// Writes a 16-bit single-channel PNG, atomically.
void writeU16Png(const std::filesystem::path& path, const core::ImageU16& image);

}  // namespace pomeseg::io
