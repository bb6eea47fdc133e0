#include "engine/io/image_io.h"

#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/io/atomic_file.h"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string_view>

namespace pomeseg::io {
namespace {

void quietOpenCv() {
  static std::once_flag once;
  std::call_once(once, [] { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
}

/// A PNG must end with its IEND chunk (within the last 64 bytes, allowing a little trailing data): a truncated one is
/// refused here, before libpng would print its own complaint on stderr.
void checkPngIsWhole(const std::filesystem::path& path, std::uintmax_t size) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    throw core::InputError(path.string(), "cannot open file");
  }
  std::array<char, 8> head{};
  const bool png = std::fread(head.data(), 1, head.size(), f) == head.size() &&
                   std::memcmp(head.data(), "\x89PNG\r\n\x1a\n", head.size()) == 0;
  std::array<char, 64> tail{};
  const auto tailBytes = static_cast<long>(std::min<std::uintmax_t>(tail.size(), size));
  std::size_t got = 0;
  if (png && std::fseek(f, -tailBytes, SEEK_END) == 0) {
    got = std::fread(tail.data(), 1, static_cast<std::size_t>(tailBytes), f);
  }
  std::fclose(f);
  if (png && std::string_view(tail.data(), got).find("IEND") == std::string_view::npos) {
    throw core::InputError(path.string(), "truncated PNG (it does not end with an IEND chunk)");
  }
}

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24U) | (std::uint32_t{p[1]} << 16U) | (std::uint32_t{p[2]} << 8U) | p[3];
}

/// A PNG declaring more pixels than memory allows is refused before OpenCV allocates them (decoding, the colour
/// conversion and pomeseg's image: three copies).
void refuseAboveMemoryCeiling(const std::filesystem::path& path) {
  const std::optional<PngHeader> header = readPngHeader(path);
  if (!header) {
    return;
  }
  core::refuseAboveMemoryCeiling(
      header->decodedBytes(3), path.string(),
      "declares " + std::to_string(header->width) + " x " + std::to_string(header->height) + " pixels: reading it");
}

cv::Mat load(const std::filesystem::path& path) {
  quietOpenCv();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw core::InputError(path.string(), "no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw core::InputError(path.string(), "is a directory, not an image");
  }
  if (std::filesystem::file_size(path, ec) == 0) {
    throw core::InputError(path.string(), "empty file (0 bytes)");
  }
  checkPngIsWhole(path, std::filesystem::file_size(path, ec));
  refuseAboveMemoryCeiling(path);
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw core::InputError(path.string(), std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) {
    throw core::InputError(path.string(), "not a readable image (truncated or not PNG/JPEG?)");
  }
  return image;
}

std::string describe(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U    ? "8-bit"
                     : depth == CV_16U ? "16-bit"
                     : depth == CV_32F ? "32-bit float"
                                       : "other-typed";
  return std::string(bits) + " " + std::to_string(m.channels()) + "-channel";
}

void write(const std::filesystem::path& path, const cv::Mat& mat, const char* extension = ".png") {
  quietOpenCv();
  replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::vector<uchar> bytes;
    const std::vector<int> params =
        std::string(extension) == ".png" ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 1} : std::vector<int>{};
    if (!cv::imencode(extension, mat, bytes, params)) {
      throw core::InputError(path.string(), "cannot encode PNG");
    }
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw core::InputError(path.string(), "cannot create file");
    }
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      throw core::InputError(path.string(), "cannot write (disk full?)");
    }
  });
}

}  // namespace

std::optional<PngHeader> readPngHeader(const std::filesystem::path& path) {
  std::array<unsigned char, 26> head{};
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    throw core::InputError(path.string(), "cannot open file");
  }
  const std::size_t got = std::fread(head.data(), 1, head.size(), f);
  std::fclose(f);
  if (got < 8 || std::memcmp(head.data(), "\x89PNG\r\n\x1a\n", 8) != 0) {
    return std::nullopt;
  }
  if (got < head.size() || std::memcmp(head.data() + 12, "IHDR", 4) != 0) {
    throw core::InputError(path.string(), "PNG without its IHDR chunk first");
  }
  PngHeader header;
  header.width = bigEndian32(head.data() + 16);
  header.height = bigEndian32(head.data() + 20);
  const int bitDepth = head[24];
  const int colourType = head[25];
  // PNG sizes are at most 2^31 - 1 a side.
  if (header.width == 0 || header.height == 0 || header.width > 0x7fffffffU || header.height > 0x7fffffffU) {
    throw core::InputError(path.string(), "PNG declares " + std::to_string(header.width) + " x " +
                                              std::to_string(header.height) + " pixels");
  }
  switch (colourType) {
    case 0:
      header.channels = 1;
      break;
    case 2:
    case 3:
      header.channels = 3;
      break;
    case 4:
      header.channels = 2;
      break;
    case 6:
      header.channels = 4;
      break;
    default:
      throw core::InputError(path.string(), "PNG colour type " + std::to_string(colourType) + " does not exist");
  }
  if (bitDepth != 1 && bitDepth != 2 && bitDepth != 4 && bitDepth != 8 && bitDepth != 16) {
    throw core::InputError(path.string(), "PNG bit depth " + std::to_string(bitDepth) + " does not exist");
  }
  header.bytesPerChannel = bitDepth == 16 && colourType != 3 ? 2 : 1;
  return header;
}

core::ImageRgb8 readColorImage(const std::filesystem::path& path) {
  cv::Mat m = load(path);
  if (m.depth() != CV_8U) {
    throw core::InputError(path.string(),
                           "colour images must be 8-bit per channel, this is a " + describe(m) + " image");
  }
  cv::Mat rgb;
  switch (m.channels()) {
    case 1:
      cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB);
      break;
    case 3:
      cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
      break;
    case 4:
      cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB);
      break;
    default:
      throw core::InputError(path.string(), "unsupported colour image: " + describe(m));
  }
  core::ImageRgb8 image(rgb.cols, rgb.rows, 3);
  for (int v = 0; v < rgb.rows; ++v) {
    std::memcpy(&image.at(0, v), rgb.ptr(v), static_cast<std::size_t>(rgb.cols) * 3);
  }
  return image;
}

core::ImageU16 readU16Image(const std::filesystem::path& path) {
  const cv::Mat m = load(path);
  if (m.depth() != CV_16U || m.channels() != 1) {
    throw core::InputError(path.string(),
                           "expected a 16-bit single-channel image, this is a " + describe(m) + " image");
  }
  core::ImageU16 image(m.cols, m.rows, 1);
  for (int v = 0; v < m.rows; ++v) {
    std::memcpy(&image.at(0, v), m.ptr(v), static_cast<std::size_t>(m.cols) * 2);
  }
  return image;
}

core::ImageF32 readF32Image(const std::filesystem::path& path) {
  const cv::Mat m = load(path);
  if (m.depth() != CV_32F || m.channels() != 1) {
    throw core::InputError(
        path.string(), "expected a 32-bit float single-channel image (metres), this is a " + describe(m) + " image");
  }
  core::ImageF32 image(m.cols, m.rows, 1);
  for (int v = 0; v < m.rows; ++v) {
    std::memcpy(&image.at(0, v), m.ptr(v), static_cast<std::size_t>(m.cols) * 4);
  }
  return image;
}

bool isFloatImage(const std::filesystem::path& path) {
  return load(path).depth() == CV_32F;
}

void writeF32Tiff(const std::filesystem::path& path, const core::ImageF32& image) {
  if (image.channels != 1 || image.data.size() != image.pixels()) {
    throw core::InputError(path.string(), "refusing to write an inconsistent float image");
  }
  const cv::Mat m(image.height, image.width, CV_32FC1, const_cast<float*>(image.data.data()));
  write(path, m, ".tiff");
}

void writeColorPng(const std::filesystem::path& path, const core::ImageRgb8& image) {
  if (image.channels != 3 || image.data.size() != image.pixels() * 3) {
    throw core::InputError(path.string(), "refusing to write an inconsistent RGB image");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write(path, bgr);
}

void writeU16Png(const std::filesystem::path& path, const core::ImageU16& image) {
  if (image.channels != 1 || image.data.size() != image.pixels()) {
    throw core::InputError(path.string(), "refusing to write an inconsistent 16-bit image");
  }
  const cv::Mat m(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.data.data()));
  write(path, m);
}

}  // namespace pomeseg::io
