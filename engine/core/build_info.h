/// @brief What build of pomeseg is running: its version and the commit it was built from (for provenance records).
#pragma once

#include <string_view>

namespace pomeseg::core {

/// The project version (CMake's PROJECT_VERSION, e.g. "0.1.0").
[[nodiscard]] std::string_view buildVersion();
/// The git commit the binary was built from (40 hex digits, "-dirty" when tracked files had changes; "unknown"
/// outside a git checkout). Refreshed on every build.
[[nodiscard]] std::string_view buildCommit();

}  // namespace pomeseg::core
