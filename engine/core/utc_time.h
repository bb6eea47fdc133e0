/// @brief utcTimestamp: the current time as an ISO 8601 UTC string, for provenance records in written files.
#pragma once

#include <string>

namespace pomeseg::core {

/// e.g. "2026-12-16T22:13:29Z".
[[nodiscard]] std::string utcTimestamp();

}  // namespace pomeseg::core
