/// @brief Builds a Scene from a SceneSpec and a seed: posts, wires, trees, fruiting spurs, apples, leaves.
#pragma once

#include "engine/sim/scene.h"
#include "engine/sim/scene_spec.h"

#include <cstdint>

namespace pomeseg::sim {

/// Deterministic: the same spec and seed give the same scene on every platform.
/// Instance ids: apples first (1..A, so an apple's label equals its id), then the other objects.
/// Throws core::InputError when the spec cannot be realised (e.g. no room for the apples).
[[nodiscard]] Scene generateScene(const SceneSpec& spec, std::uint64_t seed);

}  // namespace pomeseg::sim
