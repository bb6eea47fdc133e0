/// @brief RealSense .bag recordings as sessions for pomeseg-cli (import-bag, scan --session X.bag); needs the ROS build.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

namespace pomeseg::cli {

struct BagSessionOptions {
  int every = 1;
  int maxFrames = 0;
  double syncMs = 20.0;
  double depthUnits = 0.0;
};

/// Converts `bag` into the session folder `out`; returns the summary (frames, with_pose, topics,
/// depth_units, aligned, unmatched). Throws core::InputError (also when built without ROS).
[[nodiscard]] nlohmann::json importBagSession(const std::filesystem::path& bag, const std::filesystem::path& out,
                                              const BagSessionOptions& options, bool overwrite);

}  // namespace pomeseg::cli
