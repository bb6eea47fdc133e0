/// @brief LocalSlurm: a real one-node Slurm cluster (Debian's munged, slurmctld and slurmd) on loopback in a temporary
/// folder, for tests; the destructor cancels its jobs and stops the daemons, also when a test fails.
#pragma once

#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pomeseg::test {

/// Threading: one thread uses an instance.
class LocalSlurm {
 public:
  /// Starts the three daemons and waits for the node to be idle. When the packages are absent or this is not root,
  /// nothing starts and available() is false with why() saying so; when a daemon fails to start, too (with its log).
  LocalSlurm();
  ~LocalSlurm();
  LocalSlurm(const LocalSlurm&) = delete;
  LocalSlurm& operator=(const LocalSlurm&) = delete;

  [[nodiscard]] bool available() const { return available_; }
  [[nodiscard]] const std::string& why() const { return why_; }
  /// SLURM_CONF for every Slurm client (and pomeseg-cli, which runs sbatch / squeue).
  [[nodiscard]] std::map<std::string, std::string> environment() const;
  /// Runs a program with environment().
  [[nodiscard]] ProcessResult run(const std::filesystem::path& program, const std::vector<std::string>& args,
                                  std::chrono::seconds timeout = std::chrono::seconds(60)) const;
  /// The daemons' logs (for a failing test's message).
  [[nodiscard]] std::string logs() const;

 private:
  void stop();
  TempDir dir_;
  bool available_ = false;
  std::string why_;
};

}  // namespace pomeseg::test
