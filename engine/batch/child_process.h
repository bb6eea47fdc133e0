/// @brief Runs one program to completion in a folder, its output in files, stoppable, and never outliving its
/// caller (a killed batch leaves no orphan writing into a half-made item).
#pragma once

#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// How a child ended. Threading: a plain value.
struct ChildExit {
  int status = 0;        ///< the exit status, or 128 + the signal that ended it
  int signal = 0;        ///< the signal, or 0
  bool stopped = false;  ///< ended because the stop token asked (SIGTERM, then SIGKILL after two seconds)
  double seconds = 0.0;  ///< start to exit
};

/// Runs `program args…` with `workingFolder` as its current folder, stdout appended to `stdoutFile` and stderr to
/// `stderrFile` (one file may be both), stdin from /dev/null, in a process group of its own (a stop signals the
/// group). The child is killed (SIGKILL) when the calling thread
/// ends (Linux's parent-death signal), so call it from a thread that waits. Throws std::system_error when the program
/// cannot be started (the message names it).
/// Threading: may be called from several threads at once; each call blocks its own thread.
[[nodiscard]] ChildExit runChild(const std::filesystem::path& program, const std::vector<std::string>& args,
                                 const std::filesystem::path& workingFolder, const std::filesystem::path& stdoutFile,
                                 const std::filesystem::path& stderrFile, const std::stop_token& stop);

/// The running program's own executable (/proc/self/exe).
[[nodiscard]] std::filesystem::path currentExecutable();

}  // namespace pomeseg::batch
