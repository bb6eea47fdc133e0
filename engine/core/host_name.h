/// @brief hostName: this machine's host name, for provenance records and per-host file names.
#pragma once

#include <string>

namespace pomeseg::core {

/// gethostname(), or "unknown" when it fails or is empty.
[[nodiscard]] std::string hostName();

}  // namespace pomeseg::core
