#include "engine/io/data_paths.h"

#include <cstdlib>

namespace pomeseg::io {

std::filesystem::path datasetsDirectory(const std::filesystem::path& sourceTreeFallback) {
  if (const char* env = std::getenv("POMESEG_DATASETS"); env != nullptr && *env != '\0') {
    return env;
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "pomeseg" / "datasets";
    if (std::filesystem::is_directory(installed / "scenes", ec)) {
      return installed;
    }
  }
  return sourceTreeFallback;
}

}  // namespace pomeseg::io
