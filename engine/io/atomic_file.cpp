#include "engine/io/atomic_file.h"

#include "engine/core/error.h"
#include "engine/core/host_name.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <fcntl.h>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <signal.h>
#include <unistd.h>

namespace pomeseg::io {
namespace {

constexpr std::string_view kTemporaryMark = ".tmp-";

/// The host part of a temporary's name (a host name holding '/' could not be one).
const std::string& temporaryHostPart() {
  static const std::string name = [] {
    std::string out = core::hostName();
    std::replace(out.begin(), out.end(), '/', '_');
    return out;
  }();
  return name;
}

/// The process that wrote temporary `name` (".NAME.tmp-HOST-PID-N"), when it was a process of this host.
std::optional<pid_t> writerOnThisHost(const std::string& name) {
  const auto mark = name.rfind(kTemporaryMark);
  if (name.empty() || name.front() != '.' || mark == std::string::npos) {
    return std::nullopt;
  }
  const std::string rest = name.substr(mark + kTemporaryMark.size());  // HOST-PID-N
  const auto lastDash = rest.rfind('-');
  const auto pidDash =
      lastDash == std::string::npos || lastDash == 0 ? std::string::npos : rest.rfind('-', lastDash - 1);
  if (pidDash == std::string::npos || rest.substr(0, pidDash) != temporaryHostPart()) {
    return std::nullopt;
  }
  pid_t pid = 0;
  const char* first = rest.data() + pidDash + 1;
  const char* last = rest.data() + lastDash;
  const auto [end, error] = std::from_chars(first, last, pid);
  return error == std::errc() && end == last && pid > 0 ? std::optional<pid_t>(pid) : std::nullopt;
}

/// Once per folder and process: removes the temporaries that writers of this host killed mid-save left behind (their
/// process is gone). Temporaries of live processes, and of other hosts sharing the folder, stay.
void removeDeadWritersTemporaries(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::set<std::filesystem::path> cleaned;
  std::error_code ec;
  {
    const std::lock_guard lock(mutex);
    if (!cleaned.insert(std::filesystem::absolute(dir, ec)).second) {
      return;
    }
  }
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto pid = writerOnThisHost(name);
    if (pid && *pid != ::getpid() && ::kill(*pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove(it->path(), ignored);
    }
  }
}

}  // namespace

void requireWritableFolder(const std::filesystem::path& folder, const std::string& what) {
  // The effective user's permissions (AT_EACCESS), so a process that lowered root's override is refused too.
  if (::faccessat(AT_FDCWD, folder.c_str(), W_OK | X_OK, AT_EACCESS) == 0) {
    return;
  }
  const int error = errno;
  if (error == EACCES || error == EPERM) {
    throw core::InputError(what, "folder '" + folder.string() + "' is read-only for this user (permission denied)");
  }
  if (error == EROFS) {
    throw core::InputError(what, "folder '" + folder.string() + "' is on a read-only file system");
  }
  // Anything else (a missing folder, a file in the way) is named by the caller's own checks or by the write itself.
}

void requireCreatable(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path existing = std::filesystem::absolute(path, ec);
  if (ec) {
    return;  // named by the write itself
  }
  while (!std::filesystem::exists(existing, ec) && existing.has_relative_path()) {
    existing = existing.parent_path();
  }
  if (std::filesystem::is_directory(existing, ec)) {
    requireWritableFolder(existing, path.string());
  } else if (existing != std::filesystem::absolute(path, ec)) {
    throw core::InputError(path.string(), "'" + existing.string() + "' is a file, not a folder");
  } else {
    requireWritableFolder(existing.parent_path(), path.string());  // an existing file, to be replaced
  }
}

void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& tmpPath)>& write) {
  static std::atomic<unsigned> counter{0};
  const auto dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw core::InputError(target.string(), "folder '" + dir.string() + "' does not exist");
  }
  requireWritableFolder(dir, target.string());
  const auto tmp = dir / ("." + target.filename().string() + std::string(kTemporaryMark) + temporaryHostPart() + "-" +
                          std::to_string(::getpid()) + "-" + std::to_string(counter++));
  try {
    write(tmp);
    std::filesystem::rename(tmp, target);
  } catch (const std::filesystem::filesystem_error& e) {
    std::filesystem::remove(tmp, ec);
    throw core::InputError(target.string(), std::string("cannot write: ") + e.code().message());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  try {
    removeDeadWritersTemporaries(dir);  // best effort, after the save: tidying must not turn it into an error
  } catch (const std::exception&) {
  }
}

void writeTextFile(const std::filesystem::path& target, const std::string& text) {
  replaceFileAtomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      throw core::InputError(target.string(), "cannot write the file (disk full or no permission?)");
    }
  });
}

}  // namespace pomeseg::io
