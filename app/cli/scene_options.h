/// @brief --scene FILE next to --preset (and --scenes next to --presets): a scene file wherever a preset is taken.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace pomeseg::cli {

/// Adds `--scene FILE` to `command`: a scene file (datasets/scenes/README.md) instead of the preset; it writes into the
/// same `presetOrFile` as `preset` (the --preset option, which it excludes). sim::loadScene takes either.
inline void addSceneOption(CLI::App& command, CLI::Option* preset, std::string& presetOrFile) {
  auto* scene = command
                    .add_option("--scene", presetOrFile,
                                "A scene file instead of the preset (JSON, see datasets/scenes/README.md)")
                    ->check(CLI::ExistingFile);
  if (preset != nullptr) {
    scene->excludes(preset);
  }
}

/// Adds `--scenes FILE...` (scene files) to a command that takes several presets; they are kept in `scenes` and joined
/// to the presets by scenesToRun.
inline void addScenesOption(CLI::App& command, std::vector<std::string>& scenes) {
  command.add_option("--scenes", scenes, "Scene files (JSON) to scan: after the presets given, or alone")
      ->check(CLI::ExistingFile);
}

/// The scenes a command runs: the presets, then the scene files; the default presets only when neither --presets nor
/// --scenes was given, so `--scenes FILE` alone scans just the file.
inline std::vector<std::string> scenesToRun(std::vector<std::string> presets, const CLI::Option& presetsOption,
                                            const std::vector<std::string>& scenes) {
  if (!scenes.empty() && presetsOption.count() == 0) {
    presets.clear();
  }
  presets.insert(presets.end(), scenes.begin(), scenes.end());
  return presets;
}

}  // namespace pomeseg::cli
