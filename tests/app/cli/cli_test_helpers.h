/// @brief Running pomeseg-cli from tests and checking the command-line contract (one error line).
#pragma once

#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pomeseg::test {

inline ProcessResult runCli(const std::vector<std::string>& args) {
  return runProcess(program("pomeseg-cli"), args);
}

/// Expects a non-zero exit with exactly one stderr line containing every part.
inline void expectCliError(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
  const ProcessResult r = runCli(args);
  std::string joined;
  for (const auto& a : args) {
    joined += a + " ";
  }
  EXPECT_FALSE(r.timedOut) << joined;
  EXPECT_NE(r.exitCode, 0) << joined;
  EXPECT_NE(r.exitCode, -1) << joined << ": crashed";
  const auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 1U) << joined << "\nstderr:\n" << r.err;
  EXPECT_EQ(lines[0].rfind("pomeseg-cli: ", 0), 0U) << lines[0];
  for (const auto& part : parts) {
    EXPECT_NE(lines[0].find(part), std::string::npos) << "'" << part << "' not in: " << lines[0];
  }
  EXPECT_TRUE(r.out.empty()) << joined << ": stdout should be empty on error, got: " << r.out;
}

}  // namespace pomeseg::test
