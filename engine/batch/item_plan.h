/// @brief What one batch item runs: its effective configuration and the pomeseg-cli command of each step.
#pragma once

#include "engine/batch/manifest.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// Names inside an item's folder (docs/batch.md, "Item folders").
namespace item_files {
inline constexpr const char* kProvenance = "provenance.json";
inline constexpr const char* kConfig = "config.json";
inline constexpr const char* kRun = "run";
inline constexpr const char* kSession = "session";  ///< simulated and .bag items: the session the run was made from
inline constexpr const char* kCloud = "cloud.pcd";  ///< RGB-D items: the back-projected frame
inline constexpr const char* kEvaluation = "evaluation.json";
inline constexpr const char* kExports = "export";
inline constexpr const char* kLogs = "logs";
}  // namespace item_files

/// One pomeseg-cli invocation, run in the item's folder (its paths are relative to it). Threading: a plain value.
struct StepCommand {
  std::string step;               ///< the manifest's step name; several commands may serve one step
  std::vector<std::string> args;  ///< after the program name
  std::string stdoutFile;         ///< where its stdout goes ("" = the step's log)
  std::string folder;             ///< a folder to create before it runs ("" = none)
};

/// Everything that decides an item's outputs besides its input files and the pomeseg build.
struct ItemPlan {
  nlohmann::json config;  ///< the full effective configuration (written to config.json, passed with --config)
  std::string configSha256;
  std::vector<StepCommand> commands;
  std::string settingsSha256;  ///< over the configuration, the kind, the commands and the ground truth's path
};

/// Plans `item` with `baseConfig` (a configuration document, possibly partial; {} = the defaults) under the item's
/// overrides. Throws core::InputError naming the item when the merged configuration is not valid.
[[nodiscard]] ItemPlan planItem(const BatchItem& item, const nlohmann::json& baseConfig);

}  // namespace pomeseg::batch
