#include "engine/batch/child_process.h"

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;

/// A file descriptor closed on scope exit.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

Descriptor openForAppend(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::system_error(errno, std::generic_category(), "cannot open " + file.string());
  }
  return Descriptor(fd);
}

/// In the child, between fork and exec: only async-signal-safe calls.
/// The child holds this descriptor open until it exits: the parent sees its end as the pipe's hang-up.
constexpr int kExitPipeFd = 3;

[[noreturn]] void becomeChild(pid_t parent, const char* folder, int out, int err, int in, int exitPipe,
                              const char* program, char* const* argv, int reportPipe) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  ::setpgid(0, 0);  // a group of its own: a stop reaches whatever it started too
  if (::getppid() != parent) {
    ::_exit(127);  // the parent already died
  }
  sigset_t all;
  sigemptyset(&all);
  ::sigprocmask(SIG_SETMASK, &all, nullptr);  // the batch blocks SIGINT / SIGTERM in its threads; the child must not
  if (::chdir(folder) != 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
      ::dup2(err, STDERR_FILENO) < 0 ||
      (exitPipe == kExitPipeFd ? ::fcntl(exitPipe, F_SETFD, 0) : ::dup2(exitPipe, kExitPipeFd)) < 0) {
    const int code = errno;
    [[maybe_unused]] const auto written = ::write(reportPipe, &code, sizeof code);
    ::_exit(127);
  }
  ::execv(program, argv);
  const int code = errno;
  [[maybe_unused]] const auto written = ::write(reportPipe, &code, sizeof code);
  ::_exit(127);
}

}  // namespace

ChildExit runChild(const fs::path& program, const std::vector<std::string>& args, const fs::path& workingFolder,
                   const fs::path& stdoutFile, const fs::path& stderrFile, const std::stop_token& stop) {
  const Descriptor out = openForAppend(stdoutFile);
  const Descriptor err =
      stderrFile == stdoutFile ? Descriptor(::fcntl(out.get(), F_DUPFD_CLOEXEC, 0)) : openForAppend(stderrFile);
  const Descriptor in(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  std::vector<std::string> strings;
  strings.push_back(program.string());
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) {
    argv.push_back(s.data());
  }
  argv.push_back(nullptr);
  const std::string folder = workingFolder.string();

  std::array<int, 2> report{};
  if (::pipe2(report.data(), O_CLOEXEC) != 0) {
    throw std::system_error(errno, std::generic_category(), "pipe");
  }
  const Descriptor reportRead(report[0]);
  std::array<int, 2> exitPipe{};
  if (::pipe2(exitPipe.data(), O_CLOEXEC) != 0) {
    ::close(report[1]);
    throw std::system_error(errno, std::generic_category(), "pipe");
  }
  const Descriptor exitRead(exitPipe[0]);
  const auto started = std::chrono::steady_clock::now();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(report[1]);
    ::close(exitPipe[1]);
    throw std::system_error(errno, std::generic_category(), "fork");
  }
  if (pid == 0) {
    becomeChild(parent, folder.c_str(), out.get(), err.get(), in.get(), exitPipe[1], strings.front().c_str(),
                argv.data(), report[1]);
  }
  ::setpgid(pid, pid);  // also here: whichever of parent and child runs first, the group exists before a stop
  ::close(report[1]);
  ::close(exitPipe[1]);
  int execError = 0;
  if (::read(reportRead.get(), &execError, sizeof execError) == static_cast<ssize_t>(sizeof execError)) {
    ::waitpid(pid, nullptr, 0);
    throw std::system_error(execError, std::generic_category(), "cannot start " + program.string() + " in " + folder);
  }

  ChildExit exit;
  const Descriptor stopEvent(::eventfd(0, EFD_CLOEXEC));
  {
    const std::stop_callback onStop(stop, [&stopEvent] {
      const std::uint64_t one = 1;
      [[maybe_unused]] const auto written = ::write(stopEvent.get(), &one, sizeof one);
    });
    bool killed = false;
    while (true) {
      std::array<pollfd, 2> waits{{{exitRead.get(), POLLIN, 0}, {stopEvent.get(), POLLIN, 0}}};
      const int timeout = exit.stopped ? 2000 : -1;
      const int ready = ::poll(waits.data(), exit.stopped ? 1 : 2, timeout);
      if (ready < 0 && errno == EINTR) {
        continue;
      }
      if (ready > 0 && waits[0].revents != 0) {
        break;  // the child's end of the pipe closed: it exited
      }
      if (ready > 0 && waits[1].revents != 0 && !exit.stopped) {
        exit.stopped = true;
        ::kill(-pid, SIGTERM);
      } else if (ready == 0 && !killed) {
        killed = true;
        ::kill(-pid, SIGKILL);
      } else if (ready == 0) {
        break;  // killed, and something it started still holds the pipe: reap the child anyway
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  exit.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (WIFEXITED(status)) {
    exit.status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    exit.signal = WTERMSIG(status);
    exit.status = 128 + exit.signal;
  }
  return exit;
}

fs::path currentExecutable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : self;
}

}  // namespace pomeseg::batch
