/// @brief Registration of pomeseg-cli sub-commands; each lives in its own file.
#pragma once

#include <CLI/App.hpp>

#include <functional>

namespace pomeseg::cli {

/// What a sub-command runs once the command line is parsed; returns the exit status.
using CommandAction = std::function<int()>;

/// Adds `info FILE`.
void addInfoCommand(CLI::App& app, CommandAction& action);

}  // namespace pomeseg::cli
