/// @brief Shared output conventions of pomeseg-cli: one-line errors on stderr, --json objects on stdout.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string_view>

namespace pomeseg::cli {

/// Prints "pomeseg-cli: <message>" as one line on stderr (newlines in `message` become spaces).
void printError(std::string_view message);

/// Prints "pomeseg-cli: warning: <message>" as one line on stderr.
void printWarning(std::string_view message);

/// Prints one JSON object on one line of stdout.
void printJsonLine(const nlohmann::json& object);

}  // namespace pomeseg::cli
