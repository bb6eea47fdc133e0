#include "tests/support/background_process.h"

#include <cstring>
#include <poll.h>
#include <signal.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace pomeseg::test {

BackgroundProcess::BackgroundProcess(const std::filesystem::path& program, const std::vector<std::string>& args) {
  int pipes[2];
  if (pipe(pipes) != 0) {
    throw std::runtime_error("pipe failed");
  }
  pid_ = fork();
  if (pid_ == 0) {
    dup2(pipes[1], STDOUT_FILENO);
    close(pipes[0]);
    close(pipes[1]);
    std::vector<std::string> all{program.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(pipes[1]);
  stdout_ = pipes[0];
}

BackgroundProcess::~BackgroundProcess() {
  if (pid_ > 0) {
    (void)kill(SIGKILL);
  }
  if (stdout_ >= 0) {
    close(stdout_);
  }
}

std::optional<std::string> BackgroundProcess::readLine(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (const auto newline = buffer_.find('\n'); newline != std::string::npos) {
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      return line;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      return std::nullopt;
    }
    pollfd p{stdout_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) {
      return std::nullopt;
    }
    char chunk[512];
    const ssize_t n = read(stdout_, chunk, sizeof chunk);
    if (n <= 0) {
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

int BackgroundProcess::kill(int signal) {
  if (pid_ <= 0) {
    return -1;
  }
  ::kill(pid_, signal);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace pomeseg::test
