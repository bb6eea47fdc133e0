/// @brief --ideal EFFECT,...: turns realism effects of the simulator off (for runs that need ideal data).
#pragma once

#include "engine/sim/realism.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace pomeseg::cli {

/// Adds `--ideal EFFECT,...` to `command`; the text goes to `effects` (split and checked by idealEffects).
inline void addIdealOption(CLI::App& command, std::string& effects) {
  std::string help = "Turn realism effects of the simulator off, comma-separated: all";
  for (const auto& e : sim::realismEffects()) {
    help += ", " + e.name;
  }
  help += " (docs/simulator.md)";
  command.add_option("--ideal", effects, help);
}

/// The effects named by --ideal, checked (core::InputError naming an unknown one).
[[nodiscard]] inline std::vector<std::string> idealEffects(const std::string& text) {
  std::vector<std::string> effects = sim::splitEffectList(text);
  sim::SimulationOptions options;
  sim::SceneSpec spec;
  sim::turnOffEffects(effects, options, spec);
  return effects;
}

}  // namespace pomeseg::cli
