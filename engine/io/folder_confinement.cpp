#include "engine/io/folder_confinement.h"

#include <algorithm>

namespace pomeseg::io {

std::optional<std::filesystem::path> resolvedInside(const std::filesystem::path& folder,
                                                    const std::filesystem::path& file) {
  std::error_code ec;
  const std::filesystem::path home = std::filesystem::weakly_canonical(folder, ec);
  if (ec) {
    return std::nullopt;
  }
  const std::filesystem::path target = std::filesystem::weakly_canonical(file, ec);
  if (ec) {
    return std::nullopt;
  }
  const auto [end, unused] = std::mismatch(home.begin(), home.end(), target.begin(), target.end());
  if (end != home.end()) {
    return std::nullopt;
  }
  return target.lexically_relative(home);
}

}  // namespace pomeseg::io
