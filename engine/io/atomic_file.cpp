#include "engine/io/atomic_file.h"

#include "engine/core/error.h"

#include <atomic>
#include <unistd.h>

namespace pomeseg::io {

void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& tmpPath)>& write) {
  static std::atomic<unsigned> counter{0};
  const auto dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw core::InputError(target.string(), "folder '" + dir.string() + "' does not exist");
  }
  const auto tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                          std::to_string(counter++));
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
}

}  // namespace pomeseg::io
