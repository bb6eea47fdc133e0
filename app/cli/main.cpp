// pomeseg-cli: the pomeseg engine without a window (batch runs, benchmarks, CI).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/core/progress.h"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  using namespace pomeseg;
  CLI::App app{
      "pomeseg-cli: multi-view probabilistic segmentation of pome fruit, without a window.\n"
      "Lengths are metres, angles radians, times seconds. See README.md for the file formats.",
      "pomeseg-cli"};
  app.set_version_flag("--version", std::string("pomeseg-cli ") + POMESEG_VERSION);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App* /*app*/, const CLI::Error& e) {
    return std::string("pomeseg-cli: ") + e.what() + " (see --help)\n";
  });

  std::string memoryLimit;
  app.add_option("--memory-limit", memoryLimit,
                 "Refuse inputs that would need more memory than this (512M, 8G; 0: no ceiling; default: "
                 "POMESEG_MEMORY_LIMIT, else 80 % of the memory this process may use)")
      ->each([&](const std::string& text) {
        const auto bytes = core::parseByteSize(text);
        if (!bytes) {
          throw CLI::ValidationError("--memory-limit", "'" + text + "' is not a size such as 512M or 8G");
        }
        core::setMemoryCeiling(*bytes, "--memory-limit " + text);
      });
  cli::CommandAction action;
  cli::addInfoCommand(app, action);
  cli::addImportCommand(app, action);
  cli::addBagCommand(app, action);
  cli::addSimulateCommand(app, action);
  cli::addScanCommands(app, action);
  cli::addEvaluateCommand(app, action);
  cli::addExportCommand(app, action);
  cli::addTransferLabelsCommand(app, action);
  cli::addBatchCommand(app, action);
  cli::addExperimentCommand(app, action);
  cli::addBenchCommand(app, action);
  cli::addColorStatsCommand(app, action);
  cli::addColorModelCommand(app, action);
  cli::addCalibrateCommand(app, action);
  cli::addRobotCommand(app, action);

  if (argc > 1 && argv[1][0] != '-') {
    const std::string name = argv[1];
    if (app.get_subcommands([&](CLI::App* sub) { return sub->get_name() == name; }).empty()) {
      cli::printError("unknown command '" + name + "' (see --help)");
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help / --version exit 0; usage errors exit 2
  }
  try {
    return action ? action() : 0;
  } catch (const core::InputError& e) {
    cli::printError(e.what());
  } catch (const core::Cancelled&) {
    cli::printError("cancelled");
    return 130;
  } catch (const std::bad_alloc&) {
    cli::printError("out of memory");
  } catch (const std::exception& e) {
    cli::printError(std::string("internal error: ") + e.what());
  }
  return 1;
}
