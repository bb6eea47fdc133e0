/// @brief COCO run-length masks: binary masks as column-major run counts and their compressed string form.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::annotation {

/// A binary mask of `height` × `width` pixels as COCO stores it: runs over the pixels in column-major order (down each
/// column, then the next column), alternating 0 and 1, starting with 0 (a first run of 0 when the mask starts set).
struct RleMask {
  int height = 0;
  int width = 0;
  std::vector<std::uint32_t> counts;

  [[nodiscard]] std::uint64_t area() const;
  /// [x, y, w, h] in pixels (COCO's bbox of a mask: x, y the top-left pixel, w, h inclusive spans); zeros if empty.
  [[nodiscard]] std::array<int, 4> box() const;
  friend bool operator==(const RleMask&, const RleMask&) = default;
};

/// The runs of a row-major mask (`set(u, v)` true for mask pixels).
template <typename IsSet>
[[nodiscard]] RleMask encodeMask(int width, int height, IsSet set) {
  RleMask rle;
  rle.width = width;
  rle.height = height;
  bool current = false;
  std::uint32_t run = 0;
  for (int u = 0; u < width; ++u) {
    for (int v = 0; v < height; ++v) {
      if (set(u, v) != current) {
        rle.counts.push_back(run);
        run = 0;
        current = !current;
      }
      ++run;
    }
  }
  rle.counts.push_back(run);
  return rle;
}

/// The mask's pixels, row-major (v * width + u), 1 where set.
[[nodiscard]] std::vector<std::uint8_t> decodeMask(const RleMask& rle);

/// COCO's compressed counts string (the "counts" of an RLE with "size": [h, w]): each count from the fourth on as the
/// difference from the count two before, written in 5-bit groups, least significant first, each character 48 + the
/// group, with 0x20 set on every group but the last and the sign carried by bit 0x10 of the last.
[[nodiscard]] std::string compressCounts(const std::vector<std::uint32_t>& counts);
/// The counts of a compressed string; nullopt when it is malformed (a character outside the alphabet, an unfinished
/// group, a negative count).
[[nodiscard]] std::optional<std::vector<std::uint32_t>> decompressCounts(const std::string& text);

}  // namespace pomeseg::annotation
