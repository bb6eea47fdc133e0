/// @brief cellKey: the key of a point's cell in a cubic grid, shared by the sampler's fruit index and the part grid.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

namespace pomeseg::segmentation {

/// The key of the cell `offset` cells away from the one holding `p`, in a grid of edge `cell`: 21 bits per axis, so
/// cells within ±2²⁰ of the origin (±10 km at a 1 cm cell) have distinct keys.
[[nodiscard]] inline std::uint64_t cellKey(const Eigen::Vector3d& p, double cell,
                                           const Eigen::Vector3i& offset = Eigen::Vector3i::Zero()) {
  const auto axis = [&](int i) {
    const auto index = static_cast<std::int64_t>(std::floor(p[i] / cell)) + offset[i] + (std::int64_t{1} << 20);
    return static_cast<std::uint64_t>(index) & 0x1FFFFFULL;
  };
  return axis(0) | (axis(1) << 21U) | (axis(2) << 42U);
}

}  // namespace pomeseg::segmentation
