/// @brief writeSparsePcd: a huge binary PCD whose body is a hole, for tests of what happens before a huge cloud is
/// read.
#pragma once

#include "tests/support/test_paths.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace pomeseg::test {

/// Writes a binary x y z rgb PCD declaring `points` points whose body is a hole (a sparse file: no disk used, the
/// points all zero).
inline void writeSparsePcd(const std::filesystem::path& path, std::uint64_t points) {
  const std::string n = std::to_string(points);
  const std::string header = "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " + n +
                             "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n";
  writeFile(path, header);
  std::filesystem::resize_file(path, header.size() + points * 16);
}

}  // namespace pomeseg::test
