#include "engine/annotation/coco_rle.h"

#include <algorithm>
#include <limits>

namespace pomeseg::annotation {

std::uint64_t RleMask::area() const {
  std::uint64_t a = 0;
  for (std::size_t i = 1; i < counts.size(); i += 2) {
    a += counts[i];
  }
  return a;
}

std::array<int, 4> RleMask::box() const {
  if (height <= 0 || area() == 0) {
    return {0, 0, 0, 0};
  }
  int x0 = std::numeric_limits<int>::max();
  int y0 = std::numeric_limits<int>::max();
  int x1 = -1;
  int y1 = -1;
  std::uint64_t position = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (i % 2 == 1 && counts[i] > 0) {
      const std::uint64_t first = position;
      const std::uint64_t last = position + counts[i] - 1;
      const auto h = static_cast<std::uint64_t>(height);
      const int firstColumn = static_cast<int>(first / h);
      const int lastColumn = static_cast<int>(last / h);
      x0 = std::min(x0, firstColumn);
      x1 = std::max(x1, lastColumn);
      if (firstColumn == lastColumn) {
        y0 = std::min(y0, static_cast<int>(first % h));
        y1 = std::max(y1, static_cast<int>(last % h));
      } else {  // the run wraps over a column's end: it covers the top and the bottom rows
        y0 = 0;
        y1 = height - 1;
      }
    }
    position += counts[i];
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::vector<std::uint8_t> decodeMask(const RleMask& rle) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(rle.width) * static_cast<std::size_t>(rle.height), 0);
  std::uint64_t position = 0;
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    if (i % 2 == 1) {
      for (std::uint64_t p = position; p < position + rle.counts[i] && p < out.size(); ++p) {
        const auto u = static_cast<std::size_t>(p / static_cast<std::uint64_t>(rle.height));
        const auto v = static_cast<std::size_t>(p % static_cast<std::uint64_t>(rle.height));
        out[v * static_cast<std::size_t>(rle.width) + u] = 1;
      }
    }
    position += rle.counts[i];
  }
  return out;
}

std::string compressCounts(const std::vector<std::uint32_t>& counts) {
  std::string out;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    long long x = counts[i];
    if (i > 2) {
      x -= counts[i - 2];
    }
    bool more = true;
    while (more) {
      long long c = x & 0x1f;
      x >>= 5;  // arithmetic: negative differences keep their sign
      more = (c & 0x10) != 0 ? x != -1 : x != 0;
      if (more) {
        c |= 0x20;
      }
      out.push_back(static_cast<char>(c + 48));
    }
  }
  return out;
}

std::optional<std::vector<std::uint32_t>> decompressCounts(const std::string& text) {
  std::vector<std::uint32_t> counts;
  std::size_t p = 0;
  while (p < text.size()) {
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= text.size() || k > 12) {
        return std::nullopt;  // a group left unfinished, or longer than any 64-bit count
      }
      const int c = static_cast<unsigned char>(text[p]) - 48;
      if (c < 0 || c > 63) {
        return std::nullopt;
      }
      x |= static_cast<long long>(c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10) != 0) {
        x |= -(1LL << (5 * k));
      }
    }
    if (counts.size() > 2) {
      x += counts[counts.size() - 2];
    }
    if (x < 0 || x > std::numeric_limits<std::uint32_t>::max()) {
      return std::nullopt;
    }
    counts.push_back(static_cast<std::uint32_t>(x));
  }
  return counts;
}

}  // namespace pomeseg::annotation
