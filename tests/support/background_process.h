/// @brief BackgroundProcess: a child program running beside a test (a server), with line reads from its stdout and
/// kill.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::test {

/// Threading: one thread uses an instance. The destructor kills the child (SIGKILL) and reaps it.
class BackgroundProcess {
 public:
  BackgroundProcess(const std::filesystem::path& program, const std::vector<std::string>& args);
  ~BackgroundProcess();
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  /// The next line of the child's stdout, or nullopt on timeout or end of output.
  [[nodiscard]] std::optional<std::string> readLine(std::chrono::milliseconds timeout);
  /// Sends `signal` and waits for the child to end; returns its exit status (or -signal).
  int kill(int signal);
  [[nodiscard]] bool running() const { return pid_ > 0; }
  /// The process id (-1 once it was waited for).
  [[nodiscard]] int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int stdout_ = -1;
  std::string buffer_;
};

}  // namespace pomeseg::test
