/// @brief Runs a program with arguments, capturing stdout, stderr and the exit status, with a timeout.
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pomeseg::test {

struct ProcessResult {
  int exitCode = -1;  ///< -1 when killed by a signal or by the timeout
  bool timedOut = false;
  std::string out;
  std::string err;
  /// stderr split into non-empty lines
  [[nodiscard]] std::vector<std::string> errLines() const;
};

/// Runs `program` with `args`; environment = this process's plus `env` (value "" removes a
/// variable). The child is killed after `timeout`.
[[nodiscard]] ProcessResult runProcess(const std::filesystem::path& program, const std::vector<std::string>& args,
                                       std::chrono::seconds timeout = std::chrono::seconds(60),
                                       const std::map<std::string, std::string>& env = {});

}  // namespace pomeseg::test
