/// @brief --seeds A..B: a seed range, and the tuning / test split it belongs to (docs/segmentation.md).
#pragma once

#include "engine/core/error.h"

#include <cstdint>
#include <regex>
#include <string>
#include <vector>

namespace pomeseg::cli {

/// Seeds 1-999 are the tuning split (thresholds may be chosen on them); 1000 and above the test split.
constexpr std::uint64_t kFirstTestSeed = 1000;

[[nodiscard]] inline const char* splitOf(std::uint64_t seed) {
  return seed >= kFirstTestSeed ? "test" : "tuning";
}

/// "A..B" or "A": the seeds, in order. Throws core::InputError naming --seeds.
[[nodiscard]] inline std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  const std::regex range(R"(^\s*(\d+)\s*(?:\.\.\s*(\d+))?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, range) || m[1].length() > 18 || (m[2].matched && m[2].length() > 18)) {
    throw core::InputError("--seeds", "'" + text + "' is not a seed or a range A..B");
  }
  const std::uint64_t a = std::stoull(m[1].str());
  const std::uint64_t b = m[2].matched ? std::stoull(m[2].str()) : a;
  if (b < a || b - a >= 10000) {
    throw core::InputError("--seeds", "'" + text + "': the range must run upwards, at most 10000 seeds");
  }
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = a; s <= b; ++s) {
    seeds.push_back(s);
  }
  return seeds;
}

}  // namespace pomeseg::cli
