/// @brief Helpers for the io tests: small PCD/PLY texts and "this read must fail clearly" checks.
#pragma once

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <string>

namespace pomeseg::io::test {

/// A PCD header for x y z (+ extra fields), with the DATA line.
inline std::string pcdHeader(std::uint64_t points, const std::string& data = "ascii",
                             const std::string& fields = "x y z", const std::string& sizes = "4 4 4",
                             const std::string& types = "F F F", const std::string& counts = "1 1 1") {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts +
         "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) +
         "\nDATA " + data + "\n";
}

/// Expects readCloud(path) to throw InputError quickly, naming the file and containing `parts`.
inline void expectReadError(const std::filesystem::path& path, std::initializer_list<const char*> parts,
                            const CloudReadOptions& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  try {
    (void)readCloud(path, options);
    ADD_FAILURE() << path << ": expected an InputError, the read succeeded";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.filename().string()), std::string::npos) << "message does not name the file: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    for (const char* part : parts) {
      EXPECT_NE(what.find(part), std::string::npos) << "message lacks '" << part << "': " << what;
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << path << ": failing took too long";
}

}  // namespace pomeseg::io::test
