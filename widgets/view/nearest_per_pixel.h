/// @brief nearestPerPixel: the points a full-detail frame can show at all, the one nearest the camera in each pixel.
#pragma once

#include "engine/annotation/screen_selection.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pomeseg::widgets {

/// Of the `count` points at `xyz` (x, y, z per point, in the world frame), the index of the point nearest the camera in
/// each pixel of `projection`'s viewport, in pixel order (rows, then columns). Points behind the camera or outside the
/// viewport are left out; non-finite coordinates never win a pixel. Ties keep the lower index. `count` < 2^32.
///
/// Why: llvmpipe's cost grows with the points drawn, not the pixels covered, and a 1M-point cloud in an 800x600 view
/// puts several points in each covered pixel. Drawing only each pixel's nearest point keeps what the eye sees (a point
/// of two or more pixels is hidden behind the nearer one in its own pixel, or drawn) at a fraction of the cost.
///
/// Threading: pure; safe from any thread.
[[nodiscard]] std::vector<std::uint32_t> nearestPerPixel(const float* xyz, std::size_t count,
                                                         const annotation::ScreenProjection& projection);

}  // namespace pomeseg::widgets
