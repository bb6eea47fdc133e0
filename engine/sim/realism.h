/// @brief The simulator's realism, effect by effect: names for each effect and a way to turn any of them off.
#pragma once

#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"

#include <string>
#include <vector>

namespace pomeseg::sim {

/// Every effect that can be turned off, in the order docs/simulator.md describes them, with one line each.
struct RealismEffect {
  std::string name;
  std::string description;
};
[[nodiscard]] const std::vector<RealismEffect>& realismEffects();

/// Turns the named effects off in `options` (and, for scene effects, in `spec`): names from realismEffects(), or "all".
/// Throws core::InputError naming the unknown effect and listing the known ones.
void turnOffEffects(const std::vector<std::string>& effects, SimulationOptions& options, SceneSpec& spec);

/// Splits "a,b,c" (the --ideal option's value) into names, dropping blanks.
[[nodiscard]] std::vector<std::string> splitEffectList(const std::string& text);

}  // namespace pomeseg::sim
