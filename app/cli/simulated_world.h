/// @brief makeSimulatedWorld: the CLI's simulated rig for a preset (datasets from the source tree or the installed
/// copy).
#pragma once

#include "engine/io/data_paths.h"
#include "engine/scan/active_scan.h"
#include "engine/simrig/simulated_rig.h"

#include <string>

namespace pomeseg::cli {

using SimulatedWorld = simrig::SimulatedRig;

/// The rig options of a preset (or scene file), seed and per-view FK error; the rest at their defaults.
inline simrig::RigOptions rigOptions(const std::string& preset, std::uint64_t seed, double fkErrorMm,
                                     double fkErrorDeg) {
  simrig::RigOptions options;
  options.preset = preset;
  options.seed = seed;
  options.fkErrorMm = fkErrorMm;
  options.fkErrorDeg = fkErrorDeg;
  return options;
}

/// The rig of `options` (every field, e.g. armd or the realism effects turned off), datasets as above.
inline SimulatedWorld makeSimulatedWorld(const simrig::RigOptions& options) {
  return simrig::makeSimulatedRig(options, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
}

inline SimulatedWorld makeSimulatedWorld(const std::string& preset, std::uint64_t seed, double fkErrorMm,
                                         double fkErrorDeg) {
  return makeSimulatedWorld(rigOptions(preset, seed, fkErrorMm, fkErrorDeg));
}

}  // namespace pomeseg::cli
