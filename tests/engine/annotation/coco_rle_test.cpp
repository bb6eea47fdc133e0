// COCO run-length masks: column-major runs, the compressed string form both ways, areas and boxes; malformed strings
// are refused.
#include "engine/annotation/coco_rle.h"

#include <gtest/gtest.h>

#include <random>

namespace pomeseg::annotation {
namespace {

TEST(CocoRle, RunsAreColumnMajorAndStartWithTheUnsetRun) {
  // 3 rows × 2 columns; set: (u=0, v=1), (u=1, v=0), (u=1, v=1).
  const auto set = [](int u, int v) { return (u == 0 && v == 1) || (u == 1 && v <= 1); };
  const RleMask rle = encodeMask(2, 3, set);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{1, 1, 1, 2, 1}));
  EXPECT_EQ(rle.area(), 3U);
  EXPECT_EQ(rle.box(), (std::array<int, 4>{0, 0, 2, 2}));
  const RleMask full = encodeMask(2, 2, [](int, int) { return true; });
  EXPECT_EQ(full.counts, (std::vector<std::uint32_t>{0, 4}));
  EXPECT_EQ(full.box(), (std::array<int, 4>{0, 0, 2, 2}));
  const RleMask none = encodeMask(4, 4, [](int, int) { return false; });
  EXPECT_EQ(none.area(), 0U);
  EXPECT_EQ(none.box(), (std::array<int, 4>{0, 0, 0, 0}));
}

TEST(CocoRle, CompressedStringsFollowTheFormatsDefinition) {
  // Worked by hand from the definition: 4 → '4' (48 + 4); 100 = 0b11_00100 → groups 4|0x20 then 3 → "T3";
  // the fourth count is written as its difference from the second (negative here: bit 0x10 carries the sign).
  EXPECT_EQ(compressCounts({4}), "4");
  EXPECT_EQ(compressCounts({100}), "T3");
  // 0 → '0', 10 → ':', 5 → '5', then 7 − 10 = −3: its low 5 bits 0b11101 (sign bit set, nothing left) → 48 + 29.
  EXPECT_EQ(compressCounts({0, 10, 5, 7}), "0:5M");
}

TEST(CocoRle, RandomMasksRoundTrip) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 300);
    const int h = 1 + static_cast<int>(rng() % 300);
    const double p = (rng() % 100) / 100.0;
    std::vector<char> pixels(static_cast<std::size_t>(w) * h);
    std::bernoulli_distribution bit(p);
    for (auto& c : pixels) {
      c = bit(rng) ? 1 : 0;
    }
    const RleMask rle =
        encodeMask(w, h, [&](int u, int v) { return pixels[static_cast<std::size_t>(v) * w + u] != 0; });
    const auto back = decompressCounts(compressCounts(rle.counts));
    ASSERT_TRUE(back.has_value()) << trial;
    EXPECT_EQ(*back, rle.counts) << trial;
  }
  const std::vector<std::uint32_t> large{0, 4000000000U, 3, 1, 4000000000U};
  EXPECT_EQ(decompressCounts(compressCounts(large)), large);
}

TEST(CocoRle, MalformedStringsAreRefused) {
  EXPECT_FALSE(decompressCounts("T").has_value()) << "a group left unfinished";
  EXPECT_FALSE(decompressCounts("4 4").has_value()) << "a character outside the alphabet";
  EXPECT_FALSE(decompressCounts(std::string(1, '\x7f')).has_value());
  EXPECT_FALSE(decompressCounts("M").has_value()) << "a negative first count";
  EXPECT_TRUE(decompressCounts("").has_value());
  EXPECT_FALSE(decompressCounts(std::string(20, 'o')).has_value()) << "longer than any count";
}

}  // namespace
}  // namespace pomeseg::annotation
