/// @brief makeSimulatedWorld: the CLI's simulated rig for a preset (datasets from the source tree or the installed
/// copy).
#pragma once

#include "engine/io/data_paths.h"
#include "engine/scan/active_scan.h"
#include "engine/simrig/simulated_rig.h"

#include <string>

namespace pomeseg::cli {

using SimulatedWorld = simrig::SimulatedRig;

inline SimulatedWorld makeSimulatedWorld(const std::string& preset, std::uint64_t seed, double fkErrorMm,
                                         double fkErrorDeg, const std::string& armd = {},
                                         const std::string& token = {}) {
  return simrig::makeSimulatedRig({preset, seed, fkErrorMm, fkErrorDeg, armd, token},
                                  io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
}

}  // namespace pomeseg::cli
