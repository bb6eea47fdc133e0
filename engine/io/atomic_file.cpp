#include "engine/io/atomic_file.h"

#include "engine/core/error.h"

#include <atomic>
#include <fstream>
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
  const auto tmp =
      dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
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
